#pragma once
// Moving colour-bar test images, the smallest producer of the example deployment.

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <cstdint>

namespace humanav::test_pattern {

/// Fills `image` with a width x height rgb8 colour-bar pattern shifted by `frame` pixels,
/// with the frame number encoded in the first pixel row (for checks on the consumer side).
void render(humanav_msg_Image& image, uint32_t width, uint32_t height, uint64_t frame);

/// Recovers the frame number written by render(); false if the image is not a test pattern.
bool decode_frame(const humanav_msg_Image& image, uint64_t& frame);

}  // namespace humanav::test_pattern

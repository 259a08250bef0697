#include <humanav/test_pattern/test_pattern.hpp>

#include <array>
#include <cstring>

namespace humanav::test_pattern {
namespace {

constexpr std::array<std::array<uint8_t, 3>, 8> kBars{{{255, 255, 255}, {255, 255, 0}, {0, 255, 255}, {0, 255, 0},
                                                       {255, 0, 255}, {255, 0, 0}, {0, 0, 255}, {0, 0, 0}}};
constexpr uint32_t kFrameBits = 64;

}  // namespace

void render(humanav_msg_Image& image, uint32_t width, uint32_t height, uint64_t frame) {
  image.width = width;
  image.height = height;
  image.step = width * 3;
  msg::assign(image.encoding, "rgb8");
  auto data = msg::resize(image.data, size_t{image.step} * height);
  uint32_t bar_width = width / kBars.size() ? width / kBars.size() : 1;
  for (uint32_t x = 0; x < width; ++x) {
    const auto& c = kBars[((x + frame) / bar_width) % kBars.size()];
    std::memcpy(&data[x * 3], c.data(), 3);
  }
  for (uint32_t y = 1; y < height; ++y) std::memcpy(&data[size_t{y} * image.step], data.data(), image.step);
  // The frame number as black/white pixels in row 0 so the consumer can verify content.
  for (uint32_t bit = 0; bit < kFrameBits && bit < width; ++bit) {
    uint8_t v = (frame >> bit) & 1 ? 255 : 0;
    std::memset(&data[bit * 3], v, 3);
  }
}

bool decode_frame(const humanav_msg_Image& image, uint64_t& frame) {
  if (msg::view(image.encoding) != "rgb8" || image.width < kFrameBits || image.data._length < kFrameBits * 3)
    return false;
  frame = 0;
  for (uint32_t bit = 0; bit < kFrameBits; ++bit) {
    uint8_t v = image.data._buffer[bit * 3];
    if (v != 0 && v != 255) return false;
    if (v == 255) frame |= uint64_t{1} << bit;
  }
  return true;
}

}  // namespace humanav::test_pattern

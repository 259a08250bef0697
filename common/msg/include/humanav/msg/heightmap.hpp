#pragma once
// Heightmap messages <-> grid::HeightGrid (thesis 5.2, axis-aligned in the odom frame).

#include <humanav/grid/height_grid.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <string>

namespace humanav::msg {

/// The heightmap of a message; returns why it is unusable (empty when fine): sizes, a
/// resolution that is not positive, a non-finite or rotated origin, an infinite height, a
/// known cell whose variance is not a positive finite number.
std::string to_height_grid(const humanav_msg_Heightmap& m, grid::HeightGrid& out);

/// Why a grid cannot be published (empty when fine): the same checks as to_height_grid, so
/// that a writer never sends what a reader would refuse (e.g. a NaN variance of a known cell).
std::string validate_height_grid(const grid::HeightGrid& g);

/// Fills the message's geometry and cells (the header is the caller's).
void to_heightmap_msg(const grid::HeightGrid& g, humanav_msg_Heightmap& out);

}  // namespace humanav::msg

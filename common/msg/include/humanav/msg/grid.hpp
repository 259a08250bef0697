#pragma once
// OccupancyGrid messages <-> grid::Grid2D (axis-aligned grids in the map frame).

#include <humanav/grid/grid2d.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <string>

namespace humanav::msg {

/// The grid of a message; returns why it is unusable (empty when fine): sizes, a resolution that
/// is not positive, non-finite or rotated origins, values outside -1 ... 100.
std::string to_grid(const humanav_msg_OccupancyGrid& m, grid::Grid2D& out);

/// Fills the message's geometry and cells (the header is the caller's).
void to_grid_msg(const grid::Grid2D& g, humanav_msg_OccupancyGrid& out);

}  // namespace humanav::msg

#pragma once
// A* (Hart et al., 1968) on the projected 2D map with a disc-shaped robot (thesis 4.4): a cell is
// traversable when the distance transform says the disc around its centre touches no obstacle (one
// lookup). 8-connected; the cost of a move is its length times 1 + a penalty that grows as the
// clearance drops below the preferred one, so paths keep away from obstacles where there is room.
// The Euclidean distance is an admissible heuristic (every move costs at least its length).
// Hand-written: a grid A* is a page, and OMPL is for sampling-based planning.

#include <humanav/grid/distance_field.hpp>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace humanav::planner2d {

struct AStarOptions {
  double robot_radius = 0.2;          // m: the Nao as a disc (4.4)
  double preferred_clearance = 0.35;  // m: no penalty beyond this clearance
  double clearance_weight = 3.0;      // penalty factor at the robot radius (quadratic in between)
  double start_escape_radius = 0.3;   // m: around the start the robot may leave a region in collision
  size_t max_expansions = 0;          // 0: unlimited
};

/// Why the options are unusable (empty when fine).
std::string validate(const AStarOptions& options);

struct AStarResult {
  bool found = false;
  std::string reason;                  // why not found
  std::vector<Eigen::Vector2d> points; // start, cell centres, goal
  double cost = 0;                     // m, clearance penalties included
  size_t expanded = 0;
};

/// Cost multiplier of a cell with clearance c (>= 1).
double clearance_cost(double clearance, const AStarOptions& options);

/// Plans from `start` to `goal` (map coordinates). The goal must be traversable; the start may
/// be in collision (then cells within start_escape_radius of it are allowed too).
AStarResult plan(const grid::DistanceField& field, const Eigen::Vector2d& start, const Eigen::Vector2d& goal,
                 const AStarOptions& options);

/// Index of the first point at or after `from` whose disc of `radius` collides, skipping points
/// within `skip_radius` of `position` (the robot may stand close to an obstacle); nullopt when free.
std::optional<size_t> first_collision(const grid::DistanceField& field, const std::vector<Eigen::Vector2d>& points,
                                      size_t from, double radius, const Eigen::Vector2d& position, double skip_radius);

}  // namespace humanav::planner2d

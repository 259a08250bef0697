#pragma once
// Heuristics of thesis 5.3.4: the remaining time t(s) = d(s) / v_max, with d the Euclidean
// distance or the Dijkstra path cost over the heightmap's 8-neighbourhood.

#include <humanav/footstep_planner/actions.hpp>
#include <humanav/footstep_planner/terrain.hpp>

#include <vector>

namespace humanav::footstep_planner {

enum class HeuristicKind { euclidean, dijkstra };
const char* heuristic_name(HeuristicKind k);

/// Speeds and penalties derived from the action set so that neither heuristic overestimates.
struct HeuristicParams {
  double v_max = 0.15;          // m/s: the fastest progress of the robot centre over any action
  double elevation_cost = 0.4;  // m (distance-equivalent) per edge that changes height
  double max_step_height = 0.075;  // m: edges with a larger height difference are impassable
  double level = 0.005;         // m: height differences up to this are planar
  bool can_change_height = true;   // false for the planar-only set: elevating edges impassable
  static HeuristicParams for_actions(const ActionSet& actions);
};

/// Dijkstra from the goal over a coarse grid of the heightmap (cell height = highest known cell).
class DijkstraHeuristic {
 public:
  DijkstraHeuristic(const TerrainMap& map, double goal_x, double goal_y, double goal_tolerance,
                    const HeuristicParams& params, double cell = 0.02);
  /// Path cost d (m) from (x, y) to the goal region, +inf when disconnected or off the grid.
  double distance(double x, double y) const;
  double cell() const { return cell_; }

 private:
  int nx_ = 0, ny_ = 0;
  double cell_, origin_x_, origin_y_;
  std::vector<float> cost_;
};

}  // namespace humanav::footstep_planner

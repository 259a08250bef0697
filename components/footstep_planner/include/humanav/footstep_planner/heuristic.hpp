#pragma once
// Heuristics of thesis 5.3.4: the remaining time t(s) = d(s) / v_max, with d the Euclidean
// distance or the Dijkstra path cost over the heightmap's 8-neighbourhood.

#include <humanav/footstep_planner/actions.hpp>
#include <humanav/footstep_planner/ihm.hpp>
#include <humanav/footstep_planner/terrain.hpp>

#include <array>
#include <cstdint>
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

/// The upper body of every action a state outside the T posture can take (the planar and T steps
/// of every context, per stance foot), as points of the actions' IHMs (5.3.3) in the frame of the
/// robot centre (x ahead, y left; the centre beside the stance sole, FootstepPlanner::centre_of):
/// per IHM and 2 cm cell the lowest cell of the IHM there, for cells the body passes at least
/// `min_height` above the sole (arms, torso). Terrain at or above z_s + z at one point of an
/// action collides with that action (eq. 5.5); when every action of both stance feet collides,
/// a state there is a dead end. A subset of each IHM: it can only find fewer collisions.
struct BodyCore {
  struct Point {
    float x, y, z;
  };
  /// [stance foot: right, left][action and context]: the points of one IHM
  std::array<std::vector<std::vector<Point>>, 2> actions;
  double flatness = 0.008;     // a stance footprint's relief: z_s <= any of its cells + flatness
  bool empty() const { return actions[0].empty() || actions[1].empty(); }
  double radius() const;       // of the farthest point
  float min_z() const;
  static BodyCore from(const IhmSet& ihms, const ActionSet& actions, double flatness, double spacing = 0.02,
                       double min_height = 0.06);
};

/// Dijkstra from the goal over a coarse grid of the heightmap (cell height = highest known cell).
/// With a BodyCore, also over (cell, heading bin): a heading is passable at a cell unless the
/// core, placed anywhere in the cell at any heading of the bin, meets terrain that makes the state
/// a dead end; turning within a cell is free (the heuristic does not charge for turns), so the
/// passable headings of a cell form intervals and the search runs over (cell, interval) nodes. A
/// narrow passage the arms do not fit through facing forward is then passable only sideways, and
/// states facing forward in front of it are rated by the way round through a place to turn.
class DijkstraHeuristic {
 public:
  DijkstraHeuristic(const TerrainMap& map, double goal_x, double goal_y, double goal_tolerance,
                    const HeuristicParams& params, double cell = 0.02);
  DijkstraHeuristic(const TerrainMap& map, double goal_x, double goal_y, double goal_tolerance,
                    const HeuristicParams& params, double cell, const BodyCore* core, int heading_bins = 36);
  /// Path cost d (m) from (x, y) to the goal region, +inf when disconnected or off the grid.
  double distance(double x, double y) const;
  /// The same for the robot centre at heading theta (body core); +inf when the body does not fit
  /// there (a dead end). Without a core: distance(x, y).
  double distance(double x, double y, double theta) const;
  double cell() const { return cell_; }
  /// Cells x heading bins where the body does not fit (statistics, tests).
  size_t blocked_headings() const { return blocked_count_; }

 private:
  struct Interval {
    uint64_t bins;   // passable heading bins of this node
    float cost;
  };
  void compute_blocked(const TerrainMap& map, const std::vector<float>& top, const BodyCore& core,
                       double goal_x, double goal_y, double goal_tolerance);
  void search_intervals(const std::vector<float>& top, const HeuristicParams& params, double goal_x, double goal_y,
                        double goal_tolerance);
  int nx_ = 0, ny_ = 0;
  double cell_, origin_x_, origin_y_;
  std::vector<float> cost_;
  int bins_ = 0;
  std::vector<uint64_t> blocked_;          // per cell: heading bins where the body does not fit
  std::vector<int> first_interval_;        // per cell (+1 sentinel): its intervals in intervals_
  std::vector<Interval> intervals_;
  size_t blocked_count_ = 0;
};

}  // namespace humanav::footstep_planner

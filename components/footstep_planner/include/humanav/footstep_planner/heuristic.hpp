#pragma once
// Heuristics of thesis 5.3.4: the remaining time t(s) = d(s) / v_max, with d the Euclidean
// distance or the Dijkstra path cost over the heightmap's 8-neighbourhood.

#include <humanav/footstep_planner/actions.hpp>
#include <humanav/footstep_planner/ihm.hpp>
#include <humanav/footstep_planner/terrain.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

namespace humanav::footstep_planner {

enum class HeuristicKind { euclidean, dijkstra };
const char* heuristic_name(HeuristicKind k);

/// Speeds and penalties derived from the action set so that neither heuristic overestimates.
struct HeuristicParams {
  double v_max = 0.15;          // m/s: the fastest progress of the robot centre over any action
  double elevation_cost = 0.4;  // m (distance-equivalent) per edge that changes height next to a bar
  // m per edge between two places a foot can stand at different heights (a platform's edge):
  // each such edge takes a special action of its own (onto or down), twice elevation_cost
  double level_change_cost = 0.8;
  double foot_width = 0.088;    // m: a place where a foot can stand holds a flat square this wide
  double flatness = 0.008;      // m: relief of such a square (the planner's footprint limit)
  double max_step_height = 0.075;  // m: edges with a larger height difference are impassable
  double level = 0.005;         // m: height differences up to this are planar
  bool can_change_height = true;   // false for the planar-only set: elevating edges impassable
  // rad/s: the fastest turn of the robot's heading over any action outside the T posture (a
  // T-step and the special action after it count as one: together they turn back)
  double turn_rate = 1.0;
  double special_time = 0;      // s: the shortest special action (a state in the T posture still has one to do)
  // Walk regions and jumps (DijkstraHeuristic): the robot walks where it can stand (walk_margin
  // around the cell flat) and crosses anything else in one move of at most jump_length.
  bool walk_and_jump = true;
  double walk_margin = 0.07;    // m: half the side of the flat square a walk cell needs
  double jump_length = 0.40;    // m: the farthest the centre moves in a T-step and a special action
  // also jumps without a height change, past narrow spots (off: on the benchmark they open false
  // short cuts between blocks and platform corners; docs/footstep_planning.md)
  bool squeeze = false;
  // No jump where the arms hit terrain: the T-step and the special actions sweep the arms
  // 16-30 cm beside the robot's centre line, at 17 cm and more above the sole (the lowest points
  // of their IHMs there, `humanav_fsp_generate_ihms`); a jump beside a block that tall is none.
  double arm_reach = 0.18;      // m beside the robot at the takeoff and the landing (0: no arm test)
  double arm_clearance = 0.17;  // m above the higher end of the jump
  // No step-over jump across a bar higher than the T-step's swing foot clears (3.5 cm, the lowest
  // point of its IHM) and wider than fits between that foot (14 cm ahead of the stance sole) and
  // the step-over's landing heel (19 cm): docs/footstep_planning.md, "bars up to ~5 cm wide".
  double high_bar = 0.035;            // m above the jump's start
  double max_high_bar_width = 0.05;   // m
  double cell = 0.02;           // m: the coarse grid (set by DijkstraHeuristic)
  static HeuristicParams for_actions(const ActionSet& actions);
};

/// Time (s) at least needed to turn from heading `theta` to within `tolerance` of `goal_theta`:
/// a lower bound of the cost-to-go besides the distance one (the goal has a yaw tolerance).
double turn_time(double theta, double goal_theta, double tolerance, const HeuristicParams& params);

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
/// With params.walk_and_jump, first over the walk cells only (where the standing robot fits: the
/// square of 2 walk_margin around is flat), joined by planar edges at one height and by jumps
/// along 16 rays to the first walk cell beyond a stretch of other cells (<= jump_length, at most
/// one rise and one drop: a T-step and a special action, + level_change_cost; with
/// params.squeeze also none: past a narrow spot; none where the arms hit terrain beside it or over
/// a bar too wide for a step-over); then the other cells from the walk cells with the plain edges,
/// at most jump_length from the walk cell and over at most one height change, the walk cells
/// keeping their costs; then the rest from the cells with a cost, never lowering one. So two bars
/// closer than the robot's width are not a corridor, a place where no special action can start or
/// land is no crossing, and no cost travels across a region the robot does not fit through. Not a
/// strict lower bound (a gap the robot walks through may hold no walk cell); the body-aware search
/// below uses the plain edges alone (with the walk-and-jump value as a floor it closed the 0.30 m passage).
/// With a BodyCore, also over (cell, heading bin): a heading is passable at a cell unless the
/// core, placed anywhere in the cell at any heading of the bin, meets terrain that makes the state
/// a dead end; turning within a cell is free (the heuristic does not charge for turns), so the
/// passable headings of a cell form intervals and the search runs over (cell, interval) nodes. A
/// narrow passage the arms do not fit through facing forward is then passable only sideways, and
/// states facing forward in front of it are rated by the way round through a place to turn.
/// When the core is blocked nowhere, the 2D value serves every heading.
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
  /// The least of distance(x, y, theta) over all headings: on the same graph as it, for states
  /// whose heading the body core does not describe (the T posture). Without a core: distance(x, y).
  double distance_any_heading(double x, double y) const;
  double cell() const { return cell_; }
  /// Cells x heading bins where the body does not fit (statistics, tests).
  size_t blocked_headings() const { return blocked_count_; }

 private:
  struct Interval {
    uint64_t bins;   // passable heading bins of this node
    float cost;
  };
  using Open = std::priority_queue<std::pair<float, int>, std::vector<std::pair<float, int>>, std::greater<>>;
  void plain_search(const std::vector<float>& top, double cell, const HeuristicParams& params,
                    const std::vector<uint8_t>& fixed, Open& open);
  void fringe_search(const std::vector<float>& top, const std::vector<uint8_t>& keep, double cell,
                     const HeuristicParams& params, Open& open);
  void compute_blocked(const TerrainMap& map, const std::vector<float>& top, const BodyCore& core,
                       double goal_x, double goal_y, double goal_tolerance);
  void search_intervals(const std::vector<float>& top, const HeuristicParams& params, double goal_x, double goal_y,
                        double goal_tolerance);
  int nx_ = 0, ny_ = 0;
  double cell_, origin_x_, origin_y_;
  std::vector<float> cost_;
  std::vector<uint8_t> standable_;         // per cell: a foot can stand there (standable_cells)
  int bins_ = 0;
  std::vector<uint64_t> blocked_;          // per cell: heading bins where the body does not fit
  std::vector<int> first_interval_;        // per cell (+1 sentinel): its intervals in intervals_
  std::vector<Interval> intervals_;
  size_t blocked_count_ = 0;
};

}  // namespace humanav::footstep_planner

#pragma once
// 3D footstep planning among clutter (thesis 5.3): states (x, y, psi, stance foot) plus the
// Context of the last action, the Nao action set (5.4), footprint checks (5.3.2, eq. 5.4),
// whole-body collision checks with inverse heightmaps (5.3.3, eq. 5.5) and ARA* (5.3.4) with
// the Euclidean or the Dijkstra heuristic.

#include <humanav/footstep_planner/actions.hpp>
#include <humanav/footstep_planner/heuristic.hpp>
#include <humanav/footstep_planner/ihm.hpp>
#include <humanav/footstep_planner/terrain.hpp>

#include <algorithm>
#include <array>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace humanav::footstep_planner {

struct PlannerOptions {
  double cell = 0.01;               // m: the state grid of x and y
  int angle_bins = 72;              // 5 deg orientation bins
  double flatness = 0.008;          // max - min under a footprint (the engine tips beyond 1 cm)
  double footprint_grow = 0.004;    // m the footprint check looks beyond the sole
  // ... beyond the toe and heel of a planar step's landing (at least footprint_grow): a foot lands
  // up to 1 cm beyond its plan (slip, the estimate's error), and with 4 mm a toe planned on a tread
  // ended at the next riser (clutter_steps seed 1: l_ankle touched it). Sideways, where the
  // passage counts every centimetre, footprint_grow stays.
  double planar_toe_heel_grow = 0.015;
  // ... for the lead and trail of a step-over / onto / down: they follow a T-step whose slip the
  // lead cannot make up beyond its 22 cm reach, and 4 mm let the lead's heel touch the bar's far
  // edge (clutter_bar: landings 3-6 mm short, a few degrees turned). 12 mm left no step-over over
  // the bar where the camera-built map has it 5.6 cm wide (two of five runs).
  double special_footprint_grow = 0.008;
  // ... for the lead and trail of a step-onto / step-down: an edge lies behind the trail (the riser
  // it came down from, or the drop it came up over), and the trail lands up to 2 cm short
  // (clutter_steps: a trail 14 mm in front of the riser touched it at its next lift-off; on the
  // course a trail landed with its heel over the edge, 65 % supported, and the robot fell).
  // The treads (0.3 m) leave room for it; the bar's step-over window does not (special above).
  double height_change_footprint_grow = 0.02;
  // A footprint of which the map knows less than this share of cells is judged as unknown (free,
  // level; thesis 5.5): the few scattered cells a far view leaves beyond a drop are noise, 1-2 cm
  // off the floor (clutter_steps: the goal 30 cm beyond the last riser, 2.2 m away, had 3-7 % of
  // its cells known with 9 mm of relief, and was refused as "not flat" three times). Plans are
  // checked again on every map update, and executed only after the views at a stop near them.
  double min_known_share = 0.15;
  // The lead and trail of a step-onto / step-down need at least this share of their (grown)
  // footprint known: unknown cells are free and level for walking on (5.5), but a height change
  // sets the foot down at the known cells' top, and where the rest is the lower floor the sole
  // hangs over it (views 35 deg down: a lead planned across a riser over never-seen floor, half
  // on the tread, and the robot fell; clutter_steps seeds 1 and 2). 0: off.
  double height_change_min_known_share = 0.75;
  HeuristicKind heuristic = HeuristicKind::dijkstra;
  double initial_epsilon = 8.0;     // ARA* suboptimality bound of the first search (thesis 5.5.1)
  double time_limit = 5.0;          // s; <= 0: search until epsilon = 1 is done
  /// The margin of a planar step's landing (planar_toe_heel_grow, footprint_grow).
  FootprintMargin planar_margin() const { return {std::max(footprint_grow, planar_toe_heel_grow), footprint_grow}; }
  double goal_position_tolerance = 0.05;  // m, robot centre
  double goal_yaw_tolerance = 0.35;       // rad
  bool stop_after_first = false;    // return the first solution (no improvement)
  double dijkstra_cell = 0.02;      // m
  bool cpu_time_limit = false;      // time_limit and the reported times in thread CPU time (benchmarks)
  bool body_aware_heuristic = false; // Dijkstra over (cell, heading) where the body core fits (heuristic.hpp; opt-in, see docs)
  int heuristic_heading_bins = 36;
  bool goal_heading_heuristic = true;  // Dijkstra: h also >= the turn to the goal's heading (turn_time)
  bool walk_and_jump_heuristic = true; // Dijkstra over walk regions and jumps (HeuristicParams::walk_and_jump)
  bool lazy_collision_checks = true;  // the IHM test (5.5) of an edge when its target is taken from OPEN
};

enum class PlanStatus { found, no_path, timeout, map_invalid, start_invalid, goal_invalid };
const char* status_name(PlanStatus s);

/// A node of the search graph: the stance sole that just landed and its foot.
struct FootState {
  Pose2 sole;
  Foot stance = Foot::right;
  Context context = Context::together;
  double z = 0;                 // z_s: where the engine set the sole down (top of its footprint)
};

/// Where both soles stand (map frame) and which foot carries: a plan's start from feet apart.
struct StandingFeet {
  Pose2 right, left;
  Foot stance = Foot::right;
  const Pose2& sole(Foot f) const { return f == Foot::right ? right : left; }
};

/// One footstep to execute (two per step-over / onto / down: lead, then trail).
struct PlannedStep {
  Foot foot = Foot::left;       // the swing foot
  Pose2 pose;                   // its sole once set down (map frame)
  double z = 0;
  ActionKind kind = ActionKind::planar;
  int action_index = 0;
  double height = 0;            // onto / down: landing minus stance height
};

/// One planner action executed from a state.
struct Transition {
  FootState from, to;
  int action = 0;
  std::vector<PlannedStep> steps;
};

struct Solution {
  double time_s = 0, epsilon = 0, cost = 0;
  double wall_s = 0;            // wall-clock time of it (time_s is CPU time with cpu_time_limit)
};

struct PlanResult {
  PlanStatus status = PlanStatus::no_path;
  std::string reason;
  std::vector<FootState> start_states;
  std::vector<Transition> transitions;   // of the best plan
  double cost = 0;                       // s of execution
  double epsilon = 0;                    // bound of the returned plan
  double first_solution_s = -1, planning_time_s = 0;
  size_t expansions = 0;
  size_t first_solution_expansions = 0;  // states expanded until the first solution
  std::vector<Solution> solutions;       // every improvement
  bool ok() const { return status == PlanStatus::found; }
  std::vector<PlannedStep> steps() const;
};

class FootstepPlanner {
 public:
  FootstepPlanner(ActionSet actions, const IhmSet& ihms, PlannerOptions options = {});

  /// Plans from the robot standing with its centre at `start` to `goal` (map frame), the feet
  /// side by side, or standing apart at `feet`. Either foot may swing first (a start state per
  /// stance sole, its context where the other foot stands: context_of_feet); from the T posture
  /// only the T foot's special action.
  PlanResult plan(const TerrainMap& map, const Pose2& start, const Pose2& goal,
                  const std::optional<StandingFeet>& feet = std::nullopt) const;

  /// Why the plan is no longer executable on `map` (nullopt: still valid). A changed map
  /// invalidates the plan only when one of its transitions fails the checks.
  std::optional<std::string> check_plan(const TerrainMap& map, const PlanResult& plan) const;

  /// Successor of `from` by action `index`, or nullopt (and `why` when given).
  std::optional<Transition> successor(const TerrainMap& map, const TerrainIndex& summary, const FootState& from,
                                      int index, std::string* why = nullptr) const;

  const ActionSet& actions() const { return actions_; }
  const PlannerOptions& options() const { return options_; }
  PlannerOptions& options() { return options_; }
  const HeuristicParams& heuristic_params() const { return heuristic_; }
  const BodyCore& body_core() const { return body_core_; }
  /// Why the robot cannot stand with its centre at `centre` (nullopt: it can); `z` its height.
  std::optional<std::string> standing_problem(const TerrainMap& map, const Pose2& centre, double* z = nullptr) const;
  /// The same for feet standing apart: their footprints, and the standing body centred between them.
  std::optional<std::string> standing_problem(const TerrainMap& map, const StandingFeet& feet, double* z = nullptr) const;
  /// Whether the map knows too little of the footprint `s` (grown by `grow`) to judge it (min_known_share).
  bool too_sparse(const FootprintSupport& s, FootprintMargin grow, double resolution) const;
  /// The share of the footprint's cells (grown by `grow`) that the map knows.
  double known_share(const FootprintSupport& s, FootprintMargin grow, double resolution) const;
  static Pose2 centre_of(const FootState& s);
  /// The right and left soles of the robot standing with its centre at `centre` (5.3.1).
  static std::array<Pose2, 2> standing_soles(const Pose2& centre);
  static StandingFeet side_by_side(const Pose2& centre, Foot stance = Foot::right);
  const EngineLimits& limits() const { return limits_; }

 private:
  struct Tables;   // per heading bin: cos / sin and the snapped landings of every action (planner.cpp)
  struct Search;
  std::optional<Pose2> snap_within_limits(const Pose2& stance, Foot swing, const Pose2& nominal_outward,
                                          ActionKind kind) const;
  std::shared_ptr<const Tables> tables() const;
  struct GridPose;  // a state on the state grid: cell and heading bin
  struct Move;      // what an action does from a state, without the allocation of a Transition
  struct SupportCache;   // footprint support per landing on the state grid, for one plan() call
  bool try_move(const Tables& tables, const TerrainMap& map, const TerrainIndex& summary, const FootState& from,
                const GridPose* grid, int index, Move& out, std::string* why, SupportCache* cache = nullptr,
                bool check_body = true) const;
  std::optional<Transition> expand(const Tables& tables, const TerrainMap& map, const TerrainIndex& summary,
                                   const FootState& from, int index, std::string* why) const;

  ActionSet actions_;
  const IhmSet& ihms_;
  PlannerOptions options_;
  EngineLimits limits_;
  HeuristicParams heuristic_;
  BodyCore body_core_;   // the arms and every landing of the planar / T steps (heuristic.hpp)
  mutable std::mutex tables_mutex_;
  mutable std::shared_ptr<const Tables> tables_;   // rebuilt when options().cell / angle_bins change
};

}  // namespace humanav::footstep_planner

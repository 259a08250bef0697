#pragma once
// Navigation in clutter (thesis 5.5) as a state machine without DDS: the navigator's chapter-5
// mode. For a goal it
//   1. stands, looks left and right (head yaw +-17 deg, camera 50 deg down) so that
//      depth_odometry and the heightmap get a combined cloud (5.5), and waits for both updates;
//   2. asks the footstep planner for a plan from where the feet are (the planner starts from both
//      soles where they stand; a far goal without a plan is approached through a waypoint);
//   3. executes the plan with the walking engine, two footsteps at a time (a T-step with its
//      step-over / onto / down is one chunk), each chunk's first step aimed from the measured
//      stance sole at the planned landing so that slip does not accumulate;
//   4. pauses after every chunk, records the two views again, the centre of the two views turned
//      toward the next unknown area along the plan, and checks the plan: the planner reports a
//      plan the new heightmap invalidates; a stance sole too far from its planned pose, or a foot
//      that is not where the plan continues, also needs a new plan;
//   5. stops when the feet's centre is within the goal's tolerance.
// Its clock is the stamps it is given (sim time). Poses are in the plan's frame (the heightmap's:
// the drift-corrected odom frame of depth_odometry).

#include <humanav/grid/height_grid.hpp>
#include <humanav/navigator/motion_controller.hpp>
#include <humanav/navigator/navigator.hpp>
#include <humanav/robot/odometry.hpp>
#include <humanav/robot/step_action.hpp>
#include <humanav/robot/step_limits.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace humanav::navigator {

using robot::Foot;

using robot::StepAction;   // one enum with the engine and the planner
using robot::step_action_name;

/// One footstep of a plan (plan/footsteps): where the swing foot's sole lands.
struct PlanStep {
  Foot foot = Foot::left;
  geometry::Pose2 pose;
  double z = 0;
  StepAction action = StepAction::planar;
  double height = 0;          // onto / down: landing minus stance height (m)
};

/// A heightmap cell beside the plan that asks for raised views, and the highest landing near it.
struct TallCell {
  double x = 0, y = 0, height = 0, landing = 0;
};

/// Both soles in the plan frame; the stance foot is the one that landed last.
struct Feet {
  geometry::Pose2 left, right;
  Foot stance = Foot::right;
  const geometry::Pose2& sole(Foot f) const { return f == Foot::left ? left : right; }
  /// The robot's centre: midway between the soles, heading their mean.
  geometry::Pose2 centre() const;
};

struct FootstepExecutorOptions {
  int steps_per_stop = 2;                        // thesis 5.5: views every second step
  // Turning in place, two steps turn the body up to 58 deg (nao.md: 0.5 rad a step), and a stop's
  // views then share too little with the previous stop's for depth_odometry to align them (each
  // refused stop keeps the turn's slip). A chunk ends before a step after which the body (the
  // soles' mean heading) would have turned more than this since the stop; its first step always goes.
  double max_turn_per_stop = 20.0 * M_PI / 180;
  double view_yaw = 17.0 * M_PI / 180;           // thesis 5.5: +-17 deg
  double head_pitch = 20.0 * M_PI / 180;         // + the RGB-D mount's 30 deg = 50 deg down (thesis 5.5)
  // A second pair of views at every stop at near_head_pitch, right after the first, for the
  // heightmap alone (depth_odometry takes it for the same place and aligns only the first). Meant
  // with head_pitch 5 deg (35 deg down): those views reach the walls and fix the yaw that treads
  // alone leave to odometry (drift bench: all three seeds within the drift targets), but see the
  // floor only from 0.3 m ahead; the near pair maps it. Off: in the scenarios the longer stops
  // timed the bar out and the estimate's height drifted over the steps (docs/depth_odometry.md,
  // "views 35 deg down").
  bool near_views = false;
  double near_head_pitch = 20.0 * M_PI / 180;
  double max_look_yaw = 40.0 * M_PI / 180;       // the views' centre turns at most this far toward unknown cells
  // Walking sideways (the plan's landing travel_look_distance ahead lies sideways_bearing or more
  // aside), the robot faces the passage's wall inside the camera's 0.5 m minimum range: the views
  // look along the way, up to max_travel_look_yaw (depth_odometry's views.max_centre_yaw must allow it).
  double max_travel_look_yaw = 70.0 * M_PI / 180;
  // The views' centre in the plan frame (body heading + look yaw) turns at most this far from one
  // stop to the next: depth_odometry aligns each stop's cloud to the last one's, and a view that
  // swings from ahead to along the way (45-70 deg) while the body turns shares too little with it
  // (clutter_passage: stops refused turning toward the slot, each keeping the turn's slip).
  double max_view_turn_per_stop = 30.0 * M_PI / 180;
  double travel_look_distance = 0.3;              // m
  double sideways_bearing = 45.0 * M_PI / 180;
  // Raised views: at 50 deg down the camera sees nothing above ~0.2 m beyond its minimum range,
  // so an obstacle the body passes beside (a passage) is never seen at arm height. When a cell
  // beside the plan ahead is raise_above higher than the plan's own landings there (more than
  // the robot steps onto, 5.4), the stops take their two views at raised_head_pitch.
  double raised_head_pitch = -10.0 * M_PI / 180;  // + the mount's 30 deg = 20 deg down (nao.md: >= -38.5)
  double raise_above = 0.08;                      // m above the highest landing nearby (step-onto: 7 cm)
  double raise_reach = 0.2;                       // m around each planned landing searched (the arms' span)
  // Every stop beside the obstacle raised (true), or every other one (false, the low stops keep
  // the floor near the feet in view): in a passage whose walls stand at arm height the low views
  // hold too few points for depth_odometry, and a raised cloud two stops back shares too little
  // with the new one while the robot turns into the slot (clutter_passage: 3-10 refused stops per
  // run alternating, 1-3 raising every stop; docs/navigation_in_clutter.md).
  bool raise_every_stop = true;
  // Every other stop raised wherever the robot walks (beside tall obstacles as above): the low
  // stops keep the floor near the feet in view, the raised ones see the walls 1-2 m away, which
  // fix the heading on treads and open floor (humanav_bench_clutter_drift --alternate-raised-views).
  // The executor's first stop takes a second pair at head_pitch after its raised one, so that the
  // next stop's low cloud has a low cloud to be aligned to (depth_odometry keeps a same-place
  // cloud at a new pitch as that pitch's target).
  bool alternate_raised_views = false;
  // Alternating, a cloud's target at its own pitch is two stops old: turning (up to
  // max_turn_per_stop per stop) it has turned twice as far as the previous stop's cloud, and a
  // refused stop keeps the turn's slip (and maps what it sees that far off). A stop whose heading
  // differs from the last stop's by more than this keeps the last stop's pitch.
  double alternate_max_turn = 10.0 * M_PI / 180;
  double look_ahead = 1.0;                       // m of the remaining plan searched for unknown cells
  double settle_s = 0.3;                         // after a chunk before the head turns (the views wait 0.5 s, 5.5)
  double turn_s = 0.6, hold_s = 0.8, sweep_s = 1.0, return_s = 0.5;   // head motion and view times
  double update_timeout_s = 4.0;                 // after the views: wait this long for depth_odometry + heightmap
  double plan_timeout_s = 30.0;                  // for the planner's answer
  // Unanswered this long, the robot looks again and asks again (a new id): plan/footstep_goal is
  // volatile, and a planner still starting up (its inverse heightmaps: ~10 s without the cache)
  // missed the request and the stop's depth_odometry pose. plan_timeout_s counts from the first.
  double plan_retry_s = 10.0;
  double walk_timeout_s = 40.0;                  // for a chunk
  double max_deviation = 0.03;                   // m, stance sole vs plan before planar steps ...
  double max_deviation_yaw = 8.0 * M_PI / 180;
  double max_special_deviation = 0.012;          // ... and before a T-step or a special action from a planar stance
  double max_special_deviation_yaw = 4.0 * M_PI / 180;
  double max_limit_clamp = 0.01;                 // m (and 2x as rad) a corrected special step / first step may be pulled into the limits
  double separation = 0.095;                     // m between standing soles (nao.md)
  int max_plan_failures = 3;                     // consecutive empty plans: the goal fails
  // No plan to a goal farther than this: plan to a waypoint this far along the way, look again
  // from there (the far terrain mapped from closer), then plan to the goal (0: off).
  double waypoint_distance = 0.5;
  // Consecutive chunks the walking controller rejects before the goal fails; the ones before
  // are planned again from the feet (1: the first rejection fails, as before 25 Dec).
  int max_rejections = 2;
  robot::NaoStepLimits limits;
};

std::string validate(const FootstepExecutorOptions& options);

/// A relative footstep for control/footsteps.
struct FootstepOut {
  Foot swing = Foot::left;
  geometry::Pose2 displacement;   // swing sole relative to the stance sole at landing
  StepAction action = StepAction::planar;
  double height = 0;
};

struct HeadCommand {
  uint32_t id = 0;
  double yaw = 0, pitch = 0, seconds = 0.5;
};

/// One head motion of a stop's views: sent `at` seconds into the stop.
struct LookMotion {
  double at = 0, yaw = 0, pitch = 0, seconds = 0;
};

/// The head pitches of one stop's views.
struct StopViews {
  double pitch = 0;                    // the pair depth_odometry aligns
  std::optional<double> second_pitch;  // a second pair right after (near_views, or the first alternating stop's low pair)
  bool raised = false;                 // pitch is raised_head_pitch
  bool alternating = false;            // raised by alternate_raised_views
  bool kept_for_turn = false;          // alternating, but the last stop's pitch kept after a turn (alternate_max_turn)
  bool both_pitches = false;           // the first alternating stop: raised, then low
  double turned = 0;                   // rad the heading changed since the last stop
};

/// Which pitches each stop's views take (thesis 5.5 and the raised views): shared by the executor
/// and the drift bench, so that the bench measures the navigator's view sequence.
class ViewSchedule {
 public:
  explicit ViewSchedule(const FootstepExecutorOptions& options) : options_(options) {}
  /// Whether a tall obstacle beside the path can raise the next stop (raise_every_stop, or the
  /// last stop was low).
  bool tall_obstacle_counts() const { return options_.raise_every_stop || !raised_last_; }
  /// The next stop's views, raised beside a tall obstacle or (alternate_raised_views) every other
  /// stop; `heading`: the feet's at this stop (a turn since the last one: alternate_max_turn).
  StopViews next(bool tall_obstacle, double heading);

 private:
  FootstepExecutorOptions options_;
  bool raised_last_ = false;
  bool looked_before_ = false;
  double last_heading_ = 0;
};

/// A stop's head motions from its start: settle, left, right (and right, left at the second
/// pitch), back to centre_yaw; each after the previous one's motion and hold_s.
std::vector<LookMotion> look_motions(const FootstepExecutorOptions& options, double centre_yaw, const StopViews& views);

struct FootstepCommandOut {
  uint32_t id = 0;
  std::vector<FootstepOut> steps;
};

struct PlanRequest {
  uint32_t id = 0;                 // plan/footstep_goal id; the planner answers with it
  geometry::Pose2 goal;
  double position_tolerance = 0.1, yaw_tolerance = M_PI;
};

struct ExecutorOutput {
  std::optional<Status> status;
  std::optional<FootstepCommandOut> footsteps;
  std::optional<HeadCommand> head;
  std::optional<PlanRequest> request;
  std::vector<std::string> notes;   // worth a log line (why a replan, a fallback ...)
};

class FootstepExecutor {
 public:
  explicit FootstepExecutor(const FootstepExecutorOptions& options = {});

  /// A new goal in the plan frame (replaces the current one); `invalid` non-empty: refused.
  ExecutorOutput on_goal(const GoalSpec& goal, const std::string& invalid = "");
  /// The planner's answer to request `request_id`: `found` false: no plan (`reason` if known);
  /// found and empty: the robot already stands at the goal.
  ExecutorOutput on_plan(uint32_t request_id, std::vector<PlanStep> steps, const std::string& reason = "", bool found = true);
  /// Where the feet are now (plan frame).
  void on_feet(const Feet& feet) { feet_ = feet; }
  /// depth_odometry published the pose of a stop (the stamp of its combined cloud).
  void on_measurement(int64_t stamp_ns) { measurement_ns_ = std::max(measurement_ns_, stamp_ns); }
  /// A new heightmap (plan frame) with its stamp.
  void on_heightmap(int64_t stamp_ns, std::shared_ptr<const grid::HeightGrid> map);
  /// The walking controller's status: `done` when it stands after the command `command_id`.
  enum class Walk { idle, walking, done, rejected, fallen, moving_joints };
  ExecutorOutput on_walk_status(uint32_t command_id, Walk state, uint32_t steps_done, const std::string& reason);
  /// Time passes (sim clock, e.g. at every odometry sample).
  ExecutorOutput tick(int64_t now_ns);

  const Status& status() const { return status_; }
  bool active() const;
  /// The plan being executed and the index of its next step (tests, plots).
  const std::vector<PlanStep>& plan() const { return plan_; }
  size_t next_step() const { return next_; }

 private:
  enum class Phase { idle, looking, awaiting_update, requesting, walking, done };
  enum class After { decide, request };

  ExecutorOutput set_state(NavState s, std::string reason, ExecutorOutput out = {});
  ExecutorOutput start_looking(ExecutorOutput out);
  ExecutorOutput decide(ExecutorOutput out);
  ExecutorOutput request_plan(ExecutorOutput out);
  /// After a failed plan to a far goal: a waypoint waypoint_distance along the way (nullopt: none).
  std::optional<GoalSpec> waypoint_toward_goal() const;
  /// as_planned: a special action's lead as planned relative to the T stance, not re-aimed
  /// from the measured one (after the controller rejected the re-aimed lead).
  ExecutorOutput send_chunk(ExecutorOutput out, bool as_planned = false);
  ExecutorOutput fail(const std::string& why, ExecutorOutput out = {});
  std::optional<std::string> why_replan() const;
  /// The last executed step was a T-step: only its special action can follow (5.4).
  bool in_t_posture() const { return next_ > 0 && plan_[next_ - 1].action == StepAction::t_step; }
  bool at_goal() const;
  double look_centre() const;
  double limited_view_turn(double look_yaw);
  size_t look_ahead_end() const;   // needs feet_
  std::optional<TallCell> tall_obstacle_ahead() const;
  HeadCommand head(double yaw, double seconds);
  std::vector<LookMotion> look_motions() const { return navigator::look_motions(options_, look_yaw_, views_); }

  FootstepExecutorOptions options_;
  Status status_;
  GoalSpec goal_;
  std::optional<GoalSpec> waypoint_;   // planned to instead of goal_ until the feet reach it
  Phase phase_ = Phase::idle;
  int64_t now_ns_ = 0, phase_since_ns_ = 0;
  int64_t request_sent_ns_ = 0;   // when the pending plan request was sent
  int64_t unanswered_since_ns_ = -1;   // the first plan request of those not answered yet (-1: none)
  int look_stage_ = 0;
  double look_yaw_ = 0;                // centre of the current views
  ViewSchedule schedule_;
  StopViews views_;                    // of the current stop
  std::optional<double> last_view_heading_;   // the last stop's views' centre in the plan frame
  int rejections_ = 0;                 // consecutive chunks the walking controller rejected
  std::optional<Feet> feet_;
  std::shared_ptr<const grid::HeightGrid> map_;
  int64_t map_ns_ = -1, measurement_ns_ = -1;
  std::vector<PlanStep> plan_;
  size_t next_ = 0;                    // next plan step to execute
  bool have_plan_ = false;
  std::string invalidated_;            // why the current plan must be replaced (empty: it is fine)
  uint32_t request_id_ = 0, pending_request_ = 0, command_id_ = 0, chunk_id_ = 0;
  size_t chunk_steps_ = 0;
  size_t chunk_begin_ = 0;             // the plan step the running chunk starts with
  bool chunk_reaimed_ = false;         // the running chunk is a special action re-aimed from the measured stance
  int plan_failures_ = 0;
  int unusable_plans_ = 0;   // consecutive fresh plans whose first step the feet cannot make
};

}  // namespace humanav::navigator

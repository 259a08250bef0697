#pragma once
// The simulated Nao's body: walking engine, joint-trajectory controller and whole-body physics
// (kinematic, with foot support, slip, collisions and falls). Pure C++, stepped by the sim clock.
//
// Two models of one robot meet here. The CONTROLLER plans in encoder space with the nominal
// kinematics, like NAOqi on the real robot: it solves leg IK for the commanded torso and swing
// sole (walking_gait) and commands servo angles q_cmd. The BODY is the true robot: its joints
// are q_true = q_cmd + offset (servo semantics, thesis 2.3), the stance sole rests on the ground,
// and everything else follows by true forward kinematics. Where the two disagree (joint offsets,
// feet slipping, uneven landings) the robot ends up elsewhere than its odometry believes, as a
// real Nao does (thesis 5.5.2).

#include <humanav/robot/leg_ik.hpp>
#include <humanav/sim/scene.hpp>
#include <humanav/sim/scene_geometry.hpp>
#include <humanav/sim/true_robot.hpp>
#include <humanav/sim/walking_gait.hpp>
#include <humanav/sim/walking_limits.hpp>
#include <humanav/sim/walking_slip.hpp>
#include <humanav/sim/walking_types.hpp>
#include <humanav/sim/world_collision.hpp>

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace humanav::sim {

/// When a landing makes the robot fall (thesis 5.3.2: the footprint must be supported, flat
/// enough, and within the action's height difference, eq. 5.4).
struct FallRules {
  int samples_x = 8, samples_y = 5;      // grid of support samples under the sole's footprint
  double support_band = 0.01;            // a sample within this of the landing height supports the sole (m)
  double min_support_fraction = 0.7;     // less supported than this: the foot tips over an edge
  double level_tolerance = 0.01;         // planar / T / over: landing height vs the stance sole (m)
  double height_tolerance = 0.015;       // onto / down: landing height vs the commanded height (m)
  double search_above = 0.15;            // ground up to this above the planned landing stops the foot (m)
};

struct WalkingParams {
  GaitParams gait;
  ControllerLimits limits;
  SlipModel slip;
  FallRules falls;
  bool check_collisions = true;          // whole-body FCL checks every tick (off: faster drift statistics)
  double reach_position_tolerance = 1e-3;  // IK residual beyond which a planned motion is unreachable (m)
  double reach_rotation_tolerance = 0.01;  // (rad)
  double stance_blend_duration = 0.2;    // s over which the body settles onto a new stance foot
  int reach_samples_per_step = 12;       // IK checks per step when validating a command
};

/// The walking posture of the arms and head (NAOqi-like), servo commands per joint name.
const std::vector<std::pair<std::string, double>>& walk_arm_posture();

class WalkingEngine {
 public:
  /// `robot` is copied (its joint offsets make the body differ from the controller's model);
  /// `scene` must outlive the engine. The robot stands at scene.robot.pose (or is held there in
  /// fixed-base mode). `seed` drives the slip; same seed, same run.
  WalkingEngine(const TrueRobot& robot, const Scene& scene, WalkingParams params = {}, uint64_t seed = 1);
  WalkingEngine(const WalkingEngine&) = delete;
  WalkingEngine& operator=(const WalkingEngine&) = delete;

  // ---- commands: a rejected command changes nothing and says why ----
  CommandResult command(const FootstepCommand& command);
  CommandResult command(const WalkCommand& command);
  CommandResult command(const JointTrajectory& trajectory);
  /// Stands the robot up where it lies (after a fall) and clears all motion.
  void reset();

  /// Advances the simulation by dt (sim clock, ns).
  void step(int64_t dt_ns);

  // ---- state (ground truth, world frame) ----
  int64_t time_ns() const { return now_ns_; }
  double time() const { return 1e-9 * static_cast<double>(now_ns_); }
  const Pose3& torso_pose() const { return torso_world_; }
  /// World angular velocity of the torso over the last step (rad/s), for the IMU.
  const Eigen::Vector3d& torso_angular_velocity() const { return angular_velocity_; }
  /// True joint angles (what the body does) and the servo commands (what the encoders aim at).
  const robot::JointVector<double>& joint_positions() const { return q_true_; }
  const robot::JointVector<double>& commanded_joint_positions() const { return q_cmd_; }
  Foot stance_foot() const { return stance_; }
  Pose3 sole_pose(Foot foot) const;
  /// Poses of every link of the true robot in the world.
  std::vector<Pose3> link_poses() const;
  bool fixed_base() const { return fixed_base_; }
  bool fallen() const { return fallen_; }
  bool walking() const { return phase_.has_value() || !queue_.empty() || velocity_.has_value(); }

  const std::vector<Contact>& contacts() const { return contacts_; }
  const std::vector<SelfContact>& self_contacts() const { return self_contacts_; }
  const CollisionCounters& counters() const { return counters_; }
  const WalkStatus& status() const { return status_; }
  /// Events since the last call (oldest first); the last one stays readable with last_event().
  std::vector<MotionEvent> take_events();
  const std::optional<MotionEvent>& last_event() const { return last_event_; }

  /// Largest sole position residual of the leg IK so far (m): ~0 when every motion was reachable.
  double max_ik_error() const { return max_ik_error_; }

  const TrueRobot& robot() const { return robot_; }
  const SceneGeometry& world() const { return world_; }
  const WalkingParams& params() const { return params_; }
  const FootSlip& slip() const { return slip_; }

 private:
  struct ActiveTrajectory {
    uint32_t id = 0;
    std::vector<int> variables;
    std::vector<double> start;                 // commanded positions when it began
    std::vector<std::vector<double>> targets;  // per point, per variable
    std::vector<int64_t> times_ns;
    int64_t started_ns = 0;
    bool moves_legs = false;
  };
  /// What the controller will be doing once the queued motion is over, for validating new steps.
  struct PlanContext {
    GaitState state;
    std::optional<Foot> next_swing;            // alternation of feet (none when standing)
    std::optional<FootstepAction> previous;    // action of the step before
    robot::JointVector<double> q;
    Eigen::Matrix3d torso_correction = Eigen::Matrix3d::Identity();
  };

  // commands
  CommandResult reject(uint32_t id, const std::string& reason);
  void accept(uint32_t id, bool walk_command);
  std::optional<std::string> walking_blocked() const;
  PlanContext plan_context(bool replace_queue) const;
  std::optional<std::string> check_and_clip(PlanContext& context, RelativeFootstep& step) const;
  /// Follows `phase` from time `from` to its end in `samples` leg IK solves, carrying context.q
  /// along; says where a sample is out of reach.
  std::optional<std::string> check_reachable(PlanContext& context, const GaitPhase& phase, double from,
                                             int samples) const;
  int ticks_until(double seconds) const;   // control ticks (the rate step() is called at)

  // walking (controller)
  void advance_walk(int64_t dt_ns);
  bool start_next_phase();
  std::optional<RelativeFootstep> next_step();
  void begin_step(RelativeFootstep step);
  void finish_phase();
  void finish_step();
  void track(const GaitSample& sample);
  robot::LegIkResult solve_legs(Foot stance, const GaitSample& sample, robot::JointVector<double>& q,
                                Eigen::Matrix3d& torso_correction) const;
  void switch_controller_stance();
  GaitState joints_gait_state() const;
  const robot::Chain& controller_chain(Foot stance) const;   // stance sole -> other sole

  // body
  struct Landing {
    std::optional<Pose3> sole;                 // settled pose, when the foot is supported
    std::string failure;                       // why the robot falls otherwise
  };
  Landing land(const Pose3& swing_world, const RelativeFootstep& step) const;
  Pose3 slipped(const Pose3& landed, const RelativeFootstep& step);
  void set_stance(Foot foot, const Pose3& sole_world);
  void fall(const std::string& reason);
  void refresh_true_joints();
  Pose3 torso_world_now() const;
  Pose3 sole_world_now(Foot foot) const;
  geometry::Pose2 standing_centre() const;
  void update_body(int64_t dt_ns);
  void check_collisions();
  void advance_trajectory();
  void apply_holds();
  void emit(MotionEvent::Kind kind, const std::string& text);
  void update_status();

  TrueRobot robot_;
  const Scene& scene_;
  WalkingParams params_;
  SceneGeometry world_;
  WorldCollision collision_;
  robot::LegIk ik_;
  FootSlip slip_;
  std::vector<int> leg_variables_;
  struct ArmVariables {
    int left_pitch, right_pitch, left_roll, right_roll;
  } arm_variables_{};
  int torso_link_, left_sole_, right_sole_;
  robot::Chain left_to_torso_, right_to_torso_, left_to_right_, right_to_left_;
  bool fixed_base_ = false;
  Pose3 fixed_torso_ = Pose3::Identity();

  int64_t now_ns_ = 0;
  int64_t tick_ns_ = 10'000'000;   // last step() period: the IK rate of the controller
  robot::JointVector<double> q_cmd_, q_true_, q_hold_;   // q_hold_: last commanded posture of every joint
  std::vector<bool> in_trajectory_;

  // controller
  GaitState gait_;
  std::optional<GaitPhase> phase_;
  int64_t phase_elapsed_ns_ = 0;
  std::deque<RelativeFootstep> queue_;
  std::optional<WalkCommand> velocity_;       // active velocity walk; zero = stopping
  std::optional<FootstepAction> last_action_;
  bool gait_from_joints_ = false;             // legs were moved by a trajectory: resynchronise
  bool settled_ = true;                       // standing at rest (no sway) after the last phase
  Eigen::Matrix3d torso_correction_ = Eigen::Matrix3d::Identity();   // IK's turn of the torso (warm start)
  double arm_phase_ = 0;                      // arm swing of the current gait sample
  double arm_spread_ = 0;                     // arms held out (whole-body actions)
  double max_ik_error_ = 0;
  std::optional<ActiveTrajectory> trajectory_;

  // body
  Foot stance_ = Foot::right;
  Pose3 stance_world_ = Pose3::Identity();
  Pose3 blend_ = Pose3::Identity();          // world correction fading out after a stance change
  int64_t blend_remaining_ns_ = 0;
  Pose3 torso_world_ = Pose3::Identity();
  Pose3 fallen_torso_ = Pose3::Identity();
  Eigen::Vector3d angular_velocity_ = Eigen::Vector3d::Zero();
  bool fallen_ = false;

  // reporting
  std::vector<Contact> contacts_;
  std::vector<SelfContact> self_contacts_;
  RisingEdgeCounter world_edges_, self_edges_;
  CollisionCounters counters_;
  WalkStatus status_;
  bool rejected_sticky_ = false;              // status shows the rejection until a command is accepted
  bool ever_commanded_ = false;
  std::vector<MotionEvent> events_;
  std::optional<MotionEvent> last_event_;
};

}  // namespace humanav::sim

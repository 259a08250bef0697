#pragma once
// The walking engine's motion generator: where the torso and the swing sole are at each instant
// of a step, expressed in the stance sole's frame. Pure functions of the step and time, shared by
// the execution (walking_engine) and by the validation of commands (reachability of a plan).
//
// A step is a double-support phase followed by the swing of the other foot. The torso sways
// laterally with the steps (the oscillation the steady-image detector of thesis 3.3.1 relies
// on): while one foot carries it, it moves over towards that foot and leans to that side (the
// hip gives under the load), reaching its extreme in mid swing, where it rests for a moment
// (zero lateral velocity). The camera's lateral inclination thus swings by +-5 deg, well beyond
// the 3 deg detection threshold, with its extrema at the steady moments.
// At lift-off and touchdown the torso is centred and upright. With the stance leg tilted
// sideways at touchdown, its pitch joints turn about non-horizontal axes, so an undetected
// pitch offset of the true robot would turn the landing foot (yaw = offset x sin(tilt)) and FK
// odometry would drift in yaw several times more than the Nao's of thesis 5.5.2.

#include <humanav/sim/walking_types.hpp>

namespace humanav::sim {

using geometry::Pose3;

/// Timing and swing shape of one kind of action.
struct ActionTiming {
  double duration = 0.55;               // s for the whole step
  double double_support_fraction = 0.35;  // share of the step with both feet down, before lift-off
  double clearance = 0.04;              // swing sole apex above the higher of lift-off and landing (m)
  double horizontal_hold = 0.0;         // share of the swing at each end without horizontal motion
  bool lift_then_move = false;          // whole-body motion: the torso waits for the foot to rise
  double torso_lift = 0.0;              // extra torso height in mid swing, to reach high swing feet (m)
  double torso_height_offset = 0.0;     // torso lower (-) or higher than torso_height at the end (m)
  double air_orientation_weight = 1.0;  // how flat the swing sole must stay in mid air (1: exactly)
  double torso_tilt = 0.0;              // readiness of the torso to lean for reach (LegIkWeights; 0: upright)
  bool pivot_on_inner_edge = false;     // turn the swing foot about its inner edge under the ankle, not its centre
  double arm_spread = 0.0;              // arms out for balance (0..1, see GaitParams::arm_spread_roll)
  double turn_within = 1.0;             // the swing foot's turn is done within this share of its horizontal move
};

struct GaitParams {
  double torso_height = 0.31;              // torso above the lower sole, knees bent (m)
  double stand_foot_separation = 0.095;    // between the soles when standing (nao.md)
  // Planar steps of 5.5 cm in 0.55 s walk at the Nao's 0.1 m/s (Appendix B); the swing apex is
  // the manufacturer controller's 4 cm. The special actions are slow whole-body motions (5.4).
  ActionTiming planar{};
  // The T-step turns the foot only once it is above the stance foot (its heel swings inward while
  // turning), and crouches: with the torso turned 45 deg over the T, the stance hip would
  // otherwise run out of extension (HipPitch <= 0.484) for a T-foot beside the stance toes.
  // The pivot is the inner edge under the ankle: it keeps the turning foot off the stance foot, and
  // the foot swings 11.1 cm ahead of the stance sole for a T-foot at 3 cm (1.1 cm beyond where its
  // toes started). Pivoting on the inner heel corner, which travels 13 cm forward while the foot
  // turns, swung it to 12.3 cm, 4.9 cm beyond the landed T-foot: room a bar needs before the
  // step-over (docs/walking.md).
  ActionTiming t_step{.duration = 1.5, .double_support_fraction = 0.3, .horizontal_hold = 0.3,
                      .torso_height_offset = -0.03, .pivot_on_inner_edge = true, .arm_spread = 1.0};
  // Special actions lift the foot high from the T posture before moving it; it may tip in the
  // air (toe-off) where a flat sole would leave the ankle's range, and the torso may lean to
  // reach a foot far behind it. Step-over: the foot box (5 mm above the sole) clears a 6 cm bar
  // by 2.5 cm; onto/down: 1.5 cm above the higher floor. The trail (the T foot) is turned back
  // within 60 % of its move: turning all the way, its inner heel corner swept through the lead's
  // heel (within 5 mm on the exact robot; joint offsets of 1.2 deg made it touch on 10 of 20
  // drawn robots stepping onto a platform).
  ActionTiming over{.duration = 4.0, .double_support_fraction = 0.25, .clearance = 0.08, .horizontal_hold = 0.3,
                    .lift_then_move = true, .torso_lift = 0.012, .air_orientation_weight = 0.05, .torso_tilt = 0.3,
                    .arm_spread = 1.0, .turn_within = 0.6};
  ActionTiming onto{.duration = 3.0, .double_support_fraction = 0.25, .clearance = 0.015, .horizontal_hold = 0.3,
                    .lift_then_move = true, .torso_lift = 0.012, .air_orientation_weight = 0.05, .torso_tilt = 0.3,
                    .arm_spread = 1.0, .turn_within = 0.6};
  ActionTiming down = onto;
  double settle_duration = 0.4;            // double support that centres the torso when walking stops
  double sway_lateral = 0.02;              // torso shift towards the stance foot (m)
  double sway_roll = 5.0 * M_PI / 180;     // torso lean towards the stance foot in mid swing (rad)
  double arm_swing = 0.1;                  // ShoulderPitch amplitude (rad)
  // Whole-body actions hold the arms out and forward, clear of the high-stepping legs (rad).
  double arm_spread_roll = 0.6, arm_spread_pitch = -0.4;

  const ActionTiming& timing(FootstepAction a) const;
};

/// What the controller knows between phases, in the current stance sole's frame (nominal model).
struct GaitState {
  Foot stance = Foot::right;
  Pose3 other_sole = Pose3::Identity();    // the non-stance sole
  Pose3 torso_base = Pose3::Identity();    // torso pose without the sway
  double sway = 0;                         // normalised lateral shift, +1 = fully to the torso's left
  double arm = 0;                          // arm swing phase in [-1, 1], +1 = left arm forward
  double arm_spread = 0;                   // arms held out, 0..1
};

/// One phase of the walk: a step, or the settling of the torso when the walk stops.
struct GaitPhase {
  enum class Kind { step, settle };
  Kind kind = Kind::step;
  RelativeFootstep step;                   // the (clipped) command of a step
  Foot stance = Foot::right;
  Pose3 swing_start = Pose3::Identity(), swing_end = Pose3::Identity();   // settle: the resting other sole
  Pose3 base_start = Pose3::Identity(), base_end = Pose3::Identity();
  double sway_start = 0, sway_peak = 0;    // sway_peak = +-1 towards the stance foot (0 when settling)
  double arm_start = 0, arm_end = 0;
  double spread_start = 0, spread_end = 0;
  double duration = 0, double_support = 0;
  double apex_z = 0;                       // swing sole height at the top of its path
  double torso_lift = 0;
  double horizontal_hold = 0;
  bool lift_then_move = false;
  double air_orientation_weight = 1.0;
  double torso_tilt = 0.0;
  Eigen::Vector3d swing_pivot = Eigen::Vector3d::Zero();   // point of the swing sole frame that moves straight
  double turn_within = 1.0;                // the turn is done within this share of the horizontal move
  bool ease_in = false, ease_out = false;  // the torso starts from / comes to rest
  double swing_start_time() const { return double_support; }
};

/// The commanded posture at one instant, in the stance sole's frame.
struct GaitSample {
  Pose3 torso = Pose3::Identity();
  Pose3 swing = Pose3::Identity();
  double sway = 0;                         // normalised lateral shift of the torso
  double lean = 0;                         // torso roll towards its left (rad)
  double arm = 0;
  double arm_spread = 0;
  bool swing_in_air = false;
  double swing_orientation_weight = 1.0;   // for the leg IK (LegIkWeights)
  double torso_tilt = 0.0;                 // for the leg IK (LegIkWeights)
};

/// The torso (without sway) over two soles: midway between them, heading between theirs, at
/// torso_height above the lower one. `other` is given in the frame of the first sole.
Pose3 double_support_torso(const Pose3& other, double torso_height);

/// The standing posture: soles side by side, torso centred; returns the state with `stance`.
GaitState standing_state(Foot stance, const GaitParams& params);

/// Plans the step `step` from `state` (the swing foot must be state.stance's other foot).
GaitPhase plan_step(const GaitState& state, const RelativeFootstep& step, bool starts_from_rest, bool comes_to_rest,
                    const GaitParams& params);
/// Plans the settling of the torso over both feet after the last step.
GaitPhase plan_settle(const GaitState& state, const GaitParams& params);
/// The posture at time t (s since the phase began, clamped to the phase).
GaitSample sample_phase(const GaitPhase& phase, double t, const GaitParams& params);
/// The controller state once the phase is over, expressed in the frame of the new stance sole
/// (`landed_swing`: the swing sole's pose actually reached, in the old stance frame).
GaitState state_after(const GaitPhase& phase, const Pose3& landed_swing);

/// The same posture with the other foot as the stance foot (standing: either foot may carry).
GaitState with_stance_switched(const GaitState& state);

/// The swing sole of a relative footstep, in the stance sole's frame.
Pose3 landing_pose(const RelativeFootstep& step);

double smoothstep(double u);

}  // namespace humanav::sim

#pragma once
// The Nao's footstep actions (thesis 5.4, shared/reference/nao.md) as the simulator's walking
// engine executes them (docs/walking.md): 12 planar steps, the T-step, and step-over, step-onto
// and step-down, each mirrored for the other stance foot - 16 actions per foot.
//
// Displacements are given in the engine's "outward" convention: a LEFT swing sole relative to the
// RIGHT stance sole (y to the left, away from the stance foot). A right swing foot uses the mirror
// image (x, -y, -theta) (thesis 5.4: "all motions also exist in a mirrored version").
//
// Step-over / onto / down start from the T posture (thesis 5.4, Fig. 5.4) and consist of two
// engine steps: the LEAD foot (the one that is not turned) crosses the obstacle sideways from the
// T foot, then the TRAIL foot (the T foot) follows and lands beside it, 2 cm ahead (clear of
// the bar or riser behind it when the next step slips back). One planner action covers
// both, so that the motion of each is fully determined by the state it starts from (the lead foot
// starts where the T-step left it, the trail foot at the stance) and its inverse heightmap is
// exact. Onto / down are parameterised by the height difference of the lead landing (eq. 5.4).

#include <humanav/geometry/se3.hpp>
#include <humanav/robot/odometry.hpp>
#include <humanav/robot/step_action.hpp>
#include <humanav/robot/step_limits.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace humanav::footstep_planner {

using geometry::Pose2;
using robot::Foot;
using robot::foot_name;
using robot::other_foot;

using ActionKind = robot::StepAction;   // one enum with the engine and the navigator
using robot::step_action_name;
inline bool is_macro(ActionKind k) { return k == ActionKind::over || k == ActionKind::onto || k == ActionKind::down; }
/// Whether the action changes height (eq. 5.4 with a non-zero interval).
inline bool changes_height(ActionKind k) { return k == ActionKind::onto || k == ActionKind::down; }

/// What the robot's last action was. It fixes where the swing foot starts (the engine swings it
/// on a straight line from its previous footprint to the new one, walking_gait.hpp) and which
/// actions may follow (special actions start from the T posture). Part of the planner's state.
enum class Context : uint8_t {
  together,    // feet parallel side by side: standing, after a sideways step
  forward,     // after a planar step with x >= 0 (not sideways) or a special action: the swing foot is behind the stance foot
  backward,    // after a planar step with x < 0: the swing foot is ahead of the stance foot
  t_posture,   // after a T-step: only step-over / onto / down may follow
};
inline constexpr int kNumContexts = 4;
const char* context_name(Context c);

struct Action {
  int index = 0;                 // 0..15, FootstepPlan.steps[].action_index
  ActionKind kind = ActionKind::planar;
  std::string name;
  Pose2 step;                    // planar, T: swing sole relative to the stance sole (outward convention)
  Pose2 lead;                    // special: lead sole relative to the T (stance) sole (outward convention)
  Pose2 trail;                   // special: trail (T) sole relative to the lead sole (outward convention)
  double dz_min = 0, dz_max = 0;   // eq. 5.4: admissible z(lead landing or landing) - z(stance) (m)
  double duration = 0;           // execution time (s), walking engine timing; special: lead + trail
  double lead_duration = 0;      // special: time of the lead step alone (s)
};

/// Between the soles of the robot standing with its feet together (nao.md; the walking engine's
/// sim::GaitParams::stand_foot_separation, checked by test_footstep_planner). The robot centre
/// is half of it beside either sole.
inline constexpr double kStandingSeparation = 0.095;
inline constexpr double kHalfSeparation = kStandingSeparation / 2;
/// The level tolerance on camera-built maps: the footstep_planner node's default (the
/// controller's own tolerance for map noise), which offline replays of its problems use too.
inline constexpr double kCameraMapLevelTolerance = 0.005;

/// The robot centre a state stands for: beside its stance sole (right stance: to the left).
inline Pose2 centre_beside(const Pose2& sole, Foot stance) {
  return geometry::compose(sole, {0, stance == Foot::right ? kHalfSeparation : -kHalfSeparation, 0});
}

/// Feet this close to side by side (m, rad) count as standing together (context_of_feet, and the
/// planner node's choice between a start side by side and one from feet apart).
inline constexpr double kTogetherTolerance = 0.015;
inline constexpr double kTogetherYawTolerance = 5.0 * M_PI / 180;

/// How feet that stand apart continue: the context of the foot that swings next, `other_sole`,
/// beside the `stance_sole` (map frame). Level with it within `tolerance` (m) and parallel within
/// `yaw_tolerance` (rad): together; turned by more than a planar step turns (0.5 rad): the T
/// posture; else forward (it stands behind) or backward (ahead), as a planar step leaves it.
Context context_of_feet(const Pose2& stance_sole, const Pose2& other_sole, double tolerance = kTogetherTolerance,
                        double yaw_tolerance = kTogetherYawTolerance);

/// The controller's limits per action (docs/walking.md "Action set and controller limits"): the
/// Nao's robot::NaoStepLimits, which sim::ControllerLimits uses too, so that the planner needs no
/// simulator; test_footstep_planner checks that the two agree.
using robot::StepRange;
struct EngineLimits {
  StepRange planar = robot::NaoStepLimits{}.planar;
  StepRange t_step = robot::NaoStepLimits{}.t_step;
  StepRange special = robot::NaoStepLimits{}.onto;   // over, onto, down share x, y, theta; onto/down the heights
  double special_height = 0.07;  // |height| of onto / down (thesis 5.4: [-7, 7] cm)
  // Footprint of the URDF foot box in the sole frame (robot::Footprint: 0.16 x 0.088 m, centred
  // 2 cm ahead of the ankle and 6 mm outward) and the clearance the controller's foot-collision
  // clipping keeps between the feet.
  robot::Footprint foot;
  double foot_clearance = 0.008;

  const robot::Footprint& footprint() const { return foot; }
  const StepRange& range(ActionKind k) const {
    return k == ActionKind::planar ? planar : k == ActionKind::t_step ? t_step : special;
  }
};

/// Timing of the engine's actions (sim::GaitParams), s.
struct EngineTiming {
  double planar = 0.55, t_step = 1.5, over = 4.0, onto = 3.0, down = 3.0;
};

/// `outward` (left swing relative to right stance) for a swing of `swing` foot.
inline Pose2 mirrored_for(Foot swing, const Pose2& outward) {
  return swing == Foot::left ? outward : Pose2{outward.x, -outward.y, -outward.theta};
}

/// Why the relative step `outward` (outward convention) is outside the controller's limits for
/// action kind `kind`, or nullopt when the engine accepts it (without clipping it).
std::optional<std::string> limit_violation(ActionKind kind, const Pose2& outward, const EngineLimits& limits);

/// The same test without the explanation (the planner's inner loop).
bool within_limits(ActionKind kind, const Pose2& outward, const EngineLimits& limits);

/// Whether the two footprints (the stance at the origin, the swing at `outward`) overlap when
/// grown by half the clearance each - the engine would then move the swing foot (clipping).
bool footprints_overlap(const Pose2& outward, const EngineLimits& limits);

class ActionSet {
 public:
  struct Options {
    bool planar_only = false;        // just the 12 planar steps (the 2D planner of thesis 5.5.1)
    double level_tolerance = 0.004;  // |dz| a level action accepts (m), see TerrainLimits
    EngineTiming timing;
  };
  /// The 16 actions per foot of thesis 5.4 with the walking engine's limits and timing.
  static ActionSet nao(const Options& options);
  static ActionSet nao() { return nao(Options{}); }

  const std::vector<Action>& actions() const { return actions_; }
  const Action& operator[](int index) const { return actions_[index]; }
  size_t size() const { return actions_.size(); }
  bool planar_only() const { return planar_only_; }
  /// Actions that may follow in `context` (indices into actions()).
  const std::vector<int>& allowed(Context context) const { return allowed_[static_cast<int>(context)]; }
  /// The context after executing an action.
  static Context context_after(const Action& a);

  /// The T-step and the index of the T-step (special actions need it to know where their lead
  /// foot starts); nullopt for a planar-only set.
  std::optional<int> t_step_index() const { return t_step_; }

 private:
  std::vector<Action> actions_;
  std::array<std::vector<int>, kNumContexts> allowed_;
  std::optional<int> t_step_;
  bool planar_only_ = false;
};

}  // namespace humanav::footstep_planner

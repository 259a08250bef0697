#include <humanav/footstep_planner/actions.hpp>

#include <algorithm>
#include <cmath>

namespace humanav::footstep_planner {
namespace {


// The nao.md reference steps (swing relative to the right stance foot). Step 6's heel comes within
// the controller's foot clearance (8 mm) of the stance foot; the controller would move it outward
// by 1 cm (docs/walking.md, "Foot-collision clipping"), so the planner uses the clipped
// displacement: what it plans is what the robot does.
constexpr double kReferenceSteps[12][3] = {{0, .16, 0},      {.08, .09, 0},  {-.04, .09, 0},   {0, .12, 0},
                                           {.05, .14, 0},    {.01, .13, -.5}, {.015, .11, .5}, {.04, .12, .3},
                                           {-.03, .12, .5},  {.06, .12, 0},  {.04, .10, 0},    {-.02, .12, 0}};

}  // namespace

const char* context_name(Context c) {
  switch (c) {
    case Context::together: return "together";
    case Context::forward: return "forward";
    case Context::backward: return "backward";
    case Context::t_posture: return "T posture";
  }
  return "?";
}

bool footprints_overlap(const Pose2& outward, const EngineLimits& limits) {
  return robot::footprints_overlap(outward, limits.footprint(), limits.foot_clearance);
}

std::optional<std::string> limit_violation(ActionKind kind, const Pose2& d, const EngineLimits& limits) {
  const std::string action = step_action_name(kind);
  if (auto v = robot::step_range_violation(limits.range(kind), d)) return action + " step: " + *v;
  if (footprints_overlap(d, limits)) return action + " step: the footprints would overlap (the controller would clip it)";
  return std::nullopt;
}

bool within_limits(ActionKind kind, const Pose2& d, const EngineLimits& limits) {
  return robot::within_step_range(limits.range(kind), d) && !footprints_overlap(d, limits);
}

namespace {

/// Where a planar landing (swing relative to stance) leaves the other foot. A sideways step
/// leaves the feet parallel, as standing: the T-step that follows sweeps less far ahead than after
/// a forward step (its IHM reaches 14 instead of 18 cm beyond the stance sole), which is what
/// leaves room for a bar between it and the step-over's landing.
Context context_after_landing(const Pose2& landing) {
  if (landing.x == 0 && landing.theta == 0) return Context::together;
  return landing.x >= 0 ? Context::forward : Context::backward;
}

}  // namespace

Context context_of_feet(const Pose2& stance_sole, const Pose2& other_sole, double tolerance, double yaw_tolerance) {
  // The step that set the stance foot down, as the action set describes steps: from the other foot.
  const Pose2 landing = geometry::relative(other_sole, stance_sole);
  if (std::abs(landing.theta) > 0.5 + yaw_tolerance) return Context::t_posture;
  if (std::abs(landing.x) <= tolerance && std::abs(landing.theta) <= yaw_tolerance) return Context::together;
  return landing.x >= 0 ? Context::forward : Context::backward;
}

Context ActionSet::context_after(const Action& a) {
  switch (a.kind) {
    case ActionKind::planar: return context_after_landing(a.step);
    case ActionKind::t_step: return Context::t_posture;
    // The trail of a special action lands from the lead as a planar step would (2 cm ahead: the
    // next step swings the lead from behind).
    default: return context_after_landing(a.trail);
  }
}

ActionSet ActionSet::nao(const Options& o) {
  ActionSet set;
  set.planar_only_ = o.planar_only;
  const double level = o.level_tolerance;
  for (int i = 0; i < 12; ++i) {
    Action a;
    a.index = i;
    a.kind = ActionKind::planar;
    a.name = "planar " + std::to_string(i);
    a.step = {kReferenceSteps[i][0], kReferenceSteps[i][1], kReferenceSteps[i][2]};
    a.dz_min = -level, a.dz_max = level;
    a.duration = o.timing.planar;
    set.actions_.push_back(a);
  }
  if (!o.planar_only) {
    Action t;
    t.index = 12;
    t.kind = ActionKind::t_step;
    t.name = "T-step";
    // The swing foot turned by 90 degrees beside the stance toes (docs/walking.md, Step-over).
    t.step = {0.03, 0.125, M_PI / 2};
    t.dz_min = -level, t.dz_max = level;
    t.duration = o.timing.t_step;
    set.actions_.push_back(t);
    set.t_step_ = 12;
    // From the T posture the lead foot reaches 22 cm (over) or 20 cm (onto, down) sideways out of
    // the T foot, i.e. forward in the direction the robot faced, and turns back to that heading;
    // the trail foot follows (docs/walking.md, test/sim) and lands 2 cm ahead of the lead. The
    // next step's slip slides the robot back as a rigid body (~7 mm for a 6 cm step, plus noise):
    // a trail heel beside the lead's - a few mm beyond the bar, all the lead's reach leaves - slid
    // into the bar (Collisions.ATrailLandedAheadOfTheLeadKeepsItsHeelOffTheBarWhenTheNextStepSlips),
    // after a step-down into the riser behind it, after a step-onto over the edge.
    const Pose2 trail{0.02, kStandingSeparation, 0};
    struct Special {
      ActionKind kind;
      const char* name;
      Pose2 lead;
      double dz_min, dz_max, step_time;
    };
    const Special specials[] = {
        {ActionKind::over, "step-over", {-0.11, 0.22, M_PI / 2}, -level, level, o.timing.over},
        {ActionKind::onto, "step-onto", {-0.11, 0.20, M_PI / 2}, level, 0.07, o.timing.onto},
        // 6 cm, not the thesis' 7: the simulated legs cannot reach 7 cm down from the T posture
        // (the engine rejects it as unreachable at 41 % of the motion; tools/generate_ihms).
        {ActionKind::down, "step-down", {-0.11, 0.20, M_PI / 2}, -0.06, -level, o.timing.down},
    };
    for (const auto& s : specials) {
      Action a;
      a.index = static_cast<int>(set.actions_.size());
      a.kind = s.kind;
      a.name = s.name;
      a.lead = s.lead;
      a.trail = trail;
      a.dz_min = s.dz_min, a.dz_max = s.dz_max;
      a.lead_duration = s.step_time;
      a.duration = 2 * s.step_time;
      set.actions_.push_back(a);
    }
  }
  for (const auto& a : set.actions_) {
    if (a.kind == ActionKind::planar || a.kind == ActionKind::t_step) {
      for (Context c : {Context::together, Context::forward, Context::backward})
        set.allowed_[static_cast<int>(c)].push_back(a.index);
    } else {
      set.allowed_[static_cast<int>(Context::t_posture)].push_back(a.index);
    }
  }
  return set;
}

}  // namespace humanav::footstep_planner

#pragma once
// Scenes built in code and small drivers for the walking-engine tests.

#include <humanav/sim/walking_engine.hpp>

#include <functional>
#include <string>

namespace humanav::sim::testing {

constexpr int64_t kTick = 10'000'000;   // 100 Hz

inline SceneObject floor_plane(double size = 20.0) {
  SceneObject floor;
  floor.name = "floor";
  floor.type = SceneObject::Type::plane;
  floor.size = {size, size, 0};
  floor.walkable = true;
  return floor;
}

/// A box whose near face (towards -x) is at x = near_x, centred on y = 0.
inline SceneObject box_ahead(const std::string& name, double near_x, const Eigen::Vector3d& size, bool walkable) {
  SceneObject box;
  box.name = name;
  box.type = SceneObject::Type::box;
  box.size = size;
  box.pose = geometry::pose_from_xyz_rpy(near_x + 0.5 * size.x(), 0, 0, 0, 0, 0);
  box.walkable = walkable;
  return box;
}

inline Scene scene_with(std::vector<SceneObject> objects) {
  Scene scene;
  scene.name = "test";
  scene.objects.push_back(floor_plane());
  for (auto& o : objects) scene.objects.push_back(std::move(o));
  for (size_t i = 0; i < scene.objects.size(); ++i) scene.objects[i].id = static_cast<int>(i) + 1;
  return scene;
}

/// Parameters without slip: the body goes exactly where the controller puts it.
inline WalkingParams exact_params() {
  WalkingParams p;
  p.slip.enabled = false;
  return p;
}

/// Steps until the engine stops walking (or `max_seconds` pass); calls `each` after every tick.
inline void run_until_still(WalkingEngine& e, double max_seconds = 60, const std::function<void()>& each = {}) {
  const int64_t end = e.time_ns() + static_cast<int64_t>(max_seconds * 1e9);
  do {
    e.step(kTick);
    if (each) each();
  } while ((e.walking() || e.status().state == WalkState::moving_joints) && e.time_ns() < end);
}

inline void run_for(WalkingEngine& e, double seconds, const std::function<void()>& each = {}) {
  const int64_t end = e.time_ns() + static_cast<int64_t>(seconds * 1e9);
  while (e.time_ns() < end) {
    e.step(kTick);
    if (each) each();
  }
}

inline RelativeFootstep step(Foot swing, double x, double y, double theta,
                             FootstepAction action = FootstepAction::planar, double height = 0) {
  RelativeFootstep s;
  s.swing_foot = swing;
  s.displacement = {x, y, theta};
  s.action = action;
  s.height = height;
  return s;
}

/// The footstep from the stance sole at `stance` to the swing sole at `target` (world, planar).
inline RelativeFootstep step_between(Foot swing, const geometry::Pose2& stance, const geometry::Pose2& target,
                                     FootstepAction action = FootstepAction::planar, double height = 0) {
  const geometry::Pose2 d = geometry::relative(stance, target);
  return step(swing, d.x, d.y, d.theta, action, height);
}

inline FootstepCommand command_of(std::vector<RelativeFootstep> steps, uint32_t id = 1) {
  FootstepCommand c;
  c.id = id;
  c.steps = std::move(steps);
  return c;
}

/// N straight planar steps of `length`, starting with the left foot.
inline FootstepCommand straight_steps(int n, double length, double separation = 0.095) {
  std::vector<RelativeFootstep> steps;
  Foot swing = Foot::left;
  for (int i = 0; i < n; ++i) {
    steps.push_back(step(swing, length, swing == Foot::left ? separation : -separation, 0));
    swing = other_foot(swing);
  }
  return command_of(steps);
}

}  // namespace humanav::sim::testing

#pragma once
// Path following with velocity commands (control/walk): pure pursuit (Coulter, 1992) towards the
// point one lookahead distance ahead on the path, curvature 2 sin(alpha) / L; turning in place
// while the heading error is large (a biped turns on the spot well, but walks badly in arcs of
// small radius); slowing down towards the goal; at the goal, turning to the goal's heading when it
// matters. Limits: the Nao's walk (docs/walking.md): 0.1 m/s forward, 0.4 rad/s.

#include <humanav/navigator/motion_controller.hpp>

#include <Eigen/Core>

namespace humanav::navigator {

struct PurePursuitOptions {
  double max_speed = 0.1;             // m/s: the Nao's walking engine's limit
  double min_speed = 0.03;            // m/s: slowest forward speed while walking
  double max_turn_rate = 0.4;         // rad/s
  double min_turn_rate = 0.12;        // rad/s: slowest turn in place
  double turn_gain = 1.2;             // rad/s per rad of heading error when turning in place
  double lookahead = 0.3;             // m
  double turn_in_place_above = 0.6;   // rad heading error: stop and turn
  double walk_again_below = 0.25;     // rad: resume walking (hysteresis)
  double slowdown_distance = 0.35;    // m before the goal where the speed ramps down
};

std::string validate(const PurePursuitOptions& options);

class PurePursuitController : public MotionController {
 public:
  explicit PurePursuitController(const PurePursuitOptions& options = {});
  std::string name() const override { return "pure_pursuit"; }
  void follow(const std::vector<geometry::Pose2>& plan, const GoalSpec& goal) override;
  ControlOutput step(int64_t stamp_ns, const geometry::Pose2& robot) override;
  ControlOutput halt() override;

  /// The point the robot steers to (for tests and plots).
  const Eigen::Vector2d& target() const { return target_; }
  bool turning_in_place() const { return turning_; }

 private:
  Eigen::Vector2d lookahead_point(const Eigen::Vector2d& robot);

  PurePursuitOptions options_;
  std::vector<Eigen::Vector2d> path_;
  GoalSpec goal_;
  size_t progress_ = 0;
  bool turning_ = false, at_position_ = false, have_path_ = false;
  Eigen::Vector2d target_ = Eigen::Vector2d::Zero();
};

}  // namespace humanav::navigator

#pragma once
// The planner of thesis 4.4 as a state machine without DDS: a goal is validated against the
// projected map (on the map, not inside an obstacle for the disc robot) and planned with A*; on
// each map update the current path is checked and replanned only if it became invalid ("this way,
// we avoid oscillation while still being able to react to changes"), and when the robot has left
// it. A goal without a path is retried at each map update (an obstacle may move away).

#include <humanav/geometry/se3.hpp>
#include <humanav/planner2d/astar.hpp>

#include <optional>
#include <string>
#include <vector>

namespace humanav::planner2d {

struct PlannerOptions {
  AStarOptions astar;
  grid::DistanceFieldOptions field;
  double deviation_replan = 0.35;   // m from the path: plan again from where the robot is
};

std::string validate(const PlannerOptions& options);

enum class PlanResult { found, no_path, goal_rejected };
const char* plan_result_name(PlanResult r);

/// One answer for the goal (what plan/path carries).
struct PlanAnswer {
  uint32_t goal_id = 0;
  PlanResult result = PlanResult::no_path;
  std::string reason;                  // why no path; empty when found
  std::vector<geometry::Pose2> poses;  // found: robot -> goal, heading along the path, the goal's at the end
  double cost = 0;
  size_t expanded = 0;
  double planning_ms = 0;              // thread CPU time of A*
  std::string trigger;                 // why it planned: new goal, path blocked, left the path, retry
};

class Planner {
 public:
  explicit Planner(const PlannerOptions& options);

  /// A new goal replaces the current one; the answer comes now if map and pose are known.
  std::optional<PlanAnswer> set_goal(uint32_t id, const geometry::Pose2& goal, double position_tolerance);
  /// A new projected map: checks the path (4.4).
  std::optional<PlanAnswer> set_map(const grid::Grid2D& grid);
  /// The robot's current pose.
  std::optional<PlanAnswer> set_pose(const geometry::Pose2& robot);
  void cancel() { state_ = State::idle; }

  bool active() const { return state_ == State::following; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  const grid::DistanceField& field() const { return field_; }
  size_t replans() const { return replans_; }

 private:
  enum class State { idle, waiting, following, blocked };
  std::optional<PlanAnswer> try_plan(const std::string& trigger);
  std::optional<size_t> progress(const Eigen::Vector2d& robot, double& distance) const;

  PlannerOptions options_;
  State state_ = State::idle;
  uint32_t goal_id_ = 0;
  geometry::Pose2 goal_;
  double tolerance_ = 0.1;
  grid::DistanceField field_;
  bool have_map_ = false;
  std::optional<geometry::Pose2> robot_;
  std::vector<Eigen::Vector2d> path_;
  size_t progress_ = 0;
  size_t replans_ = 0;
};

}  // namespace humanav::planner2d

#include <humanav/planner2d/planner.hpp>
#include <humanav/process/cpu_time.hpp>

#include <cmath>
#include <ctime>
#include <sstream>

namespace humanav::planner2d {

namespace {
using process::thread_cpu_ms;
std::string point(const Eigen::Vector2d& p) {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << "(" << p.x() << ", " << p.y() << ")";
  return s.str();
}
}  // namespace

std::string validate(const PlannerOptions& o) {
  if (auto why = validate(o.astar); !why.empty()) return why;
  if (!(o.deviation_replan > 0)) return "deviation_replan must be positive";
  if (o.field.occupied_threshold < 1 || o.field.occupied_threshold > 100) return "occupied_threshold must be in 1 ... 100";
  return "";
}

const char* plan_result_name(PlanResult r) {
  switch (r) {
    case PlanResult::found: return "found";
    case PlanResult::no_path: return "no path";
    case PlanResult::goal_rejected: return "goal rejected";
  }
  return "?";
}

Planner::Planner(const PlannerOptions& options) : options_(options) {}

std::optional<PlanAnswer> Planner::set_goal(uint32_t id, const geometry::Pose2& goal, double position_tolerance) {
  goal_id_ = id;
  goal_ = goal;
  tolerance_ = position_tolerance;
  state_ = State::waiting;
  path_.clear();
  replans_ = 0;
  return try_plan("new goal");
}

std::optional<PlanAnswer> Planner::set_map(const grid::Grid2D& grid) {
  field_ = grid::DistanceField(grid, options_.field);
  have_map_ = true;
  switch (state_) {
    case State::waiting: return try_plan("new goal");
    case State::blocked: {
      auto answer = try_plan("retry at a map update");
      if (answer && answer->result == PlanResult::no_path) return std::nullopt;   // still blocked: said so already
      return answer;
    }
    case State::following: {
      // (4.4) the previous plan is kept while it is valid.
      const Eigen::Vector2d robot = robot_ ? Eigen::Vector2d(robot_->x, robot_->y) : path_.front();
      if (auto hit = first_collision(field_, path_, progress_, options_.astar.robot_radius, robot,
                                     options_.astar.start_escape_radius))
        return try_plan("path blocked at " + point(path_[*hit]));
      return std::nullopt;
    }
    case State::idle: return std::nullopt;
  }
  return std::nullopt;
}

std::optional<size_t> Planner::progress(const Eigen::Vector2d& robot, double& distance) const {
  if (path_.empty()) return std::nullopt;
  // The nearest path point, searching forward from the last progress (paths may come back on
  // themselves) within the next few metres.
  size_t best = progress_;
  double best_d = (path_[progress_] - robot).norm(), along = 0;
  for (size_t i = progress_ + 1; i < path_.size() && along < 2.0; ++i) {
    along += (path_[i] - path_[i - 1]).norm();
    const double d = (path_[i] - robot).norm();
    if (d < best_d) best_d = d, best = i;
  }
  distance = best_d;
  return best;
}

std::optional<PlanAnswer> Planner::set_pose(const geometry::Pose2& robot) {
  robot_ = robot;
  if (state_ == State::waiting) return try_plan("new goal");
  if (state_ != State::following) return std::nullopt;
  const Eigen::Vector2d p(robot.x, robot.y);
  if ((p - Eigen::Vector2d(goal_.x, goal_.y)).norm() <= tolerance_) {
    state_ = State::idle;   // arrived: nothing left to check
    return std::nullopt;
  }
  double deviation = 0;
  if (auto i = progress(p, deviation)) progress_ = *i;
  if (deviation > options_.deviation_replan) return try_plan("the robot left the path");
  return std::nullopt;
}

std::optional<PlanAnswer> Planner::try_plan(const std::string& trigger) {
  if (!have_map_ || !robot_) return std::nullopt;   // answered once both are known
  PlanAnswer a;
  a.goal_id = goal_id_;
  a.trigger = trigger;
  const Eigen::Vector2d goal(goal_.x, goal_.y), start(robot_->x, robot_->y);
  const grid::Grid2D& g = field_.grid();
  std::ostringstream why;
  why.precision(2);
  why << std::fixed;
  if (!g.cell_of(goal.x(), goal.y())) {
    why << "goal " << point(goal) << " is off the map (x " << g.origin_x << " ... " << g.origin_x + g.width * g.resolution
        << ", y " << g.origin_y << " ... " << g.origin_y + g.height * g.resolution << ")";
  } else if (g.at(*g.cell_of(goal.x(), goal.y())) == grid::kUnknown && options_.field.unknown_is_obstacle) {
    why << "goal " << point(goal) << " is in unknown space";
  } else if (const double c = field_.clearance_at(goal.x(), goal.y()); c < options_.astar.robot_radius) {
    why << "goal " << point(goal) << " is inside an obstacle (clearance " << c << " m < robot radius "
        << options_.astar.robot_radius << " m)";
  }
  if (!why.str().empty()) {
    a.result = PlanResult::goal_rejected;
    a.reason = why.str();
    state_ = State::idle;
    return a;
  }
  const double t0 = thread_cpu_ms();
  AStarResult r = plan(field_, start, goal, options_.astar);
  a.planning_ms = thread_cpu_ms() - t0;
  a.expanded = r.expanded;
  if (!r.found) {
    a.result = PlanResult::no_path;
    a.reason = r.reason;
    state_ = State::blocked;
    path_.clear();
    return a;
  }
  if (state_ == State::following || state_ == State::blocked) ++replans_;
  state_ = State::following;
  path_ = std::move(r.points);
  progress_ = 0;
  a.result = PlanResult::found;
  a.cost = r.cost;
  a.poses.reserve(path_.size());
  for (size_t i = 0; i < path_.size(); ++i) {
    const Eigen::Vector2d d = i + 1 < path_.size() ? Eigen::Vector2d(path_[i + 1] - path_[i]) : Eigen::Vector2d::Zero();
    const double theta = i + 1 < path_.size() ? std::atan2(d.y(), d.x()) : goal_.theta;
    a.poses.push_back({path_[i].x(), path_[i].y(), theta});
  }
  return a;
}

}  // namespace humanav::planner2d

#include <humanav/footstep_planner/problem_dump.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace humanav::footstep_planner {

namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

bool write_problem(const std::string& base, const TerrainMap& map, const PlanningProblem& p, std::string* error) {
  const std::string map_path = base + "_map.bin", problem_path = base + "_problem.txt";
  if (!grid::write_height_dump(map_path, map, error)) return false;
  std::ofstream f(problem_path);
  f.precision(std::numeric_limits<double>::max_digits10);   // replays the same problem
  const auto& o = p.options;
  f << "# replay: humanav_fsp_plan_on_dump " << map_path << " --problem " << problem_path << "\n"
    << "# outcome: " << p.outcome << "\n"
    << "start " << p.start.x << " " << p.start.y << " " << p.start.theta / kDeg << "\n"
    << "goal " << p.goal.x << " " << p.goal.y << " " << p.goal.theta / kDeg << "\n";
  if (p.feet)
    f << "start_feet_apart " << robot::foot_name(p.feet->stance) << " " << p.feet->right.x << " " << p.feet->right.y << " "
      << p.feet->right.theta / kDeg << " " << p.feet->left.x << " " << p.feet->left.y << " " << p.feet->left.theta / kDeg << "\n";
  f << "goal_position_tolerance " << o.goal_position_tolerance << "\n"
    << "goal_yaw_tolerance_deg " << o.goal_yaw_tolerance / kDeg << "\n"
    << "time_limit " << o.time_limit << "\n"
    << "initial_epsilon " << o.initial_epsilon << "\n"
    << "heuristic " << (o.heuristic == HeuristicKind::euclidean ? "euclid" : "dijkstra") << "\n"
    << "body_aware_heuristic " << o.body_aware_heuristic << "\n"
    << "walk_and_jump_heuristic " << o.walk_and_jump_heuristic << "\n"
    << "flatness " << o.flatness << "\n"
    << "footprint_margin " << o.footprint_grow << "\n"
    << "planar_toe_heel_margin " << o.planar_toe_heel_grow << "\n"
    << "special_footprint_margin " << o.special_footprint_grow << "\n"
    << "height_change_footprint_margin " << o.height_change_footprint_grow << "\n"
    << "min_known_share " << o.min_known_share << "\n"
    << "height_change_min_known_share " << o.height_change_min_known_share << "\n"
    << "level_tolerance " << p.level_tolerance << "\n";
  if (!f && error) *error = "cannot write " + problem_path;
  return static_cast<bool>(f);
}

std::optional<PlanningProblem> read_problem(const std::string& path, std::string* error) {
  const auto fail = [&](const std::string& why) -> std::optional<PlanningProblem> {
    if (error) *error = path + ": " + why;
    return std::nullopt;
  };
  std::ifstream f(path);
  if (!f) return fail("cannot open");
  PlanningProblem p;
  auto& o = p.options;
  bool has_start = false, has_goal = false;
  std::string line;
  for (int n = 1; std::getline(f, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key;
    in >> key;
    const auto pose = [&](Pose2& out) {
      in >> out.x >> out.y >> out.theta;
      out.theta *= kDeg;
    };
    std::string word;
    if (key == "start") pose(p.start), has_start = true;
    else if (key == "goal") pose(p.goal), has_goal = true;
    else if (key == "start_feet_apart") {   // stance, right sole, left sole
      StandingFeet feet;
      in >> word;
      if (word != "left" && word != "right") return fail("line " + std::to_string(n) + ": start_feet_apart needs left or right");
      feet.stance = word == "left" ? Foot::left : Foot::right;
      pose(feet.right);
      pose(feet.left);
      p.feet = feet;
    } else if (key == "goal_position_tolerance") in >> o.goal_position_tolerance;
    else if (key == "goal_yaw_tolerance_deg") in >> o.goal_yaw_tolerance, o.goal_yaw_tolerance *= kDeg;
    else if (key == "time_limit") in >> o.time_limit;
    else if (key == "initial_epsilon") in >> o.initial_epsilon;
    else if (key == "heuristic") in >> word, o.heuristic = word == "euclid" ? HeuristicKind::euclidean : HeuristicKind::dijkstra;
    else if (key == "body_aware_heuristic") in >> o.body_aware_heuristic;
    else if (key == "walk_and_jump_heuristic") in >> o.walk_and_jump_heuristic;
    else if (key == "flatness") in >> o.flatness;
    else if (key == "footprint_margin") in >> o.footprint_grow;
    else if (key == "planar_toe_heel_margin") in >> o.planar_toe_heel_grow;
    else if (key == "special_footprint_margin") in >> o.special_footprint_grow;
    else if (key == "height_change_footprint_margin") in >> o.height_change_footprint_grow;
    else if (key == "min_known_share") in >> o.min_known_share;
    else if (key == "height_change_min_known_share") in >> o.height_change_min_known_share;
    else if (key == "level_tolerance") in >> p.level_tolerance;
    else return fail("line " + std::to_string(n) + ": unknown key '" + key + "'");
    if (!in) return fail("line " + std::to_string(n) + ": cannot read the value of '" + key + "'");
  }
  if (!has_start || !has_goal) return fail("needs a start and a goal line");
  return p;
}

}  // namespace humanav::footstep_planner

// Replays a footstep planning problem offline: a failure the footstep_planner node wrote down
// (its `failure_dump_dir`) or any heightmap dump (test/scenario's HUMANAV_DUMP_HEIGHTMAP), so
// that it can be reproduced, profiled and probed.
// Usage:
//   humanav_fsp_plan_on_dump MAP --problem PROBLEM.txt [time_limit_s]
//   humanav_fsp_plan_on_dump MAP start_x start_y start_yaw_deg goal_x goal_y goal_yaw_deg [time_limit_s]
//   humanav_fsp_plan_on_dump MAP --probe sole_x sole_y sole_yaw_deg left|right
// Options anywhere after MAP: --median R filters the map over (2R+1)^2 cells first, as the node
// does (its written-down maps already are); --special-margin M sets special_footprint_margin (m).
// Poses are in the map's frame (the odometry frame of a run). --probe prints, for the robot
// standing on that stance sole with the other foot beside it, every action's landing or why it
// is refused, and the same for the special actions after its T-step.
#include <humanav/footstep_planner/ihm_generator.hpp>
#include <humanav/footstep_planner/planner.hpp>
#include <humanav/footstep_planner/problem_dump.hpp>
#include <humanav/grid/height_grid.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>

using namespace humanav::footstep_planner;

namespace {

constexpr double kDeg = M_PI / 180.0;

void print_successors(const FootstepPlanner& planner, const TerrainMap& map, const TerrainIndex& index,
                      const FootState& from, const std::string& indent) {
  for (const int a : planner.actions().allowed(from.context)) {
    std::string why;
    const auto t = planner.successor(map, index, from, a, &why);
    std::cout << indent << planner.actions()[a].name << " (" << a << "): ";
    if (!t) {
      std::cout << why << "\n";
      continue;
    }
    for (const auto& s : t->steps)
      std::cout << foot_name(s.foot) << " (" << s.pose.x << ", " << s.pose.y << ", " << s.pose.theta / kDeg << " deg) z "
                << s.z << "  ";
    std::cout << "\n";
    if (t->to.context == Context::t_posture) print_successors(planner, map, index, t->to, indent + "    ");
  }
}

int probe(const FootstepPlanner& planner, const TerrainMap& map, char** argv) {
  FootState from;
  from.sole = {std::atof(argv[3]), std::atof(argv[4]), std::atof(argv[5]) * kDeg};
  from.stance = std::string(argv[6]) == "left" ? Foot::left : Foot::right;
  from.context = Context::together;
  const FootprintSupport support = footprint_support(map, from.sole, from.stance, planner.limits(), planner.options().footprint_grow);
  from.z = support.top;
  std::cout << "stance " << foot_name(from.stance) << " z " << from.z << " (relief " << support.top - support.bottom
            << ", " << support.known << " known cells)\n";
  print_successors(planner, map, TerrainIndex(map), from, "  ");
  return 0;
}

int plan(const FootstepPlanner& planner, const TerrainMap& map, const PlanningProblem& problem) {
  for (const auto& [what, pose] : {std::pair{"start", problem.start}, std::pair{"goal", problem.goal}})
    if (const auto why = planner.standing_problem(map, pose)) std::cout << what << ": " << *why << "\n";
  const PlanResult r = planner.plan(map, problem.start, problem.goal, problem.feet);
  std::cout << status_name(r.status) << " " << r.reason << "; " << r.expansions << " expansions in " << r.planning_time_s
            << " s, first after " << r.first_solution_s << " s (" << r.first_solution_expansions << " expansions), cost "
            << r.cost << " s, eps " << r.epsilon << "\n";
  if (!r.ok())   // why the first expansions fail: the start's successors, action by action
    for (const auto& start : r.start_states) {
      std::cout << "from the start state " << foot_name(start.stance) << " (" << start.sole.x << ", " << start.sole.y << ", "
                << start.sole.theta / kDeg << " deg), " << context_name(start.context) << ":\n";
      print_successors(planner, map, TerrainIndex(map), start, "  ");
    }
  for (const auto& s : r.steps())
    std::cout << "  " << step_action_name(s.kind) << " " << foot_name(s.foot) << " (" << s.pose.x << ", " << s.pose.y << ", "
              << s.pose.theta / kDeg << " deg) z " << s.z << "\n";
  return r.ok() ? 0 : 1;
}

/// The Dijkstra heuristic (walk-and-jump, body-aware at the start's heading) on a line from the
/// start to the goal: where it is blind or pessimistic.
void print_heuristic_profile(const FootstepPlanner& planner, const TerrainMap& map, const PlanningProblem& problem) {
  const auto& o = planner.options();
  HeuristicParams plain = planner.heuristic_params();
  const DijkstraHeuristic walk_and_jump(map, problem.goal.x, problem.goal.y, o.goal_position_tolerance, plain, o.dijkstra_cell);
  plain.walk_and_jump = false;
  const DijkstraHeuristic body(map, problem.goal.x, problem.goal.y, o.goal_position_tolerance, plain, o.dijkstra_cell,
                               &planner.body_core(), o.heuristic_heading_bins);
  std::cout << "heuristic (m) from start to goal: body-aware blocks " << body.blocked_headings() << " (cell, heading) pairs\n"
            << "      x       y  walk-and-jump  body-aware\n";
  const double dx = problem.goal.x - problem.start.x, dy = problem.goal.y - problem.start.y;
  const int n = static_cast<int>(std::hypot(dx, dy) / 0.05);
  for (int i = 0; i <= n; ++i) {
    const double x = problem.start.x + dx * i / n, y = problem.start.y + dy * i / n;
    std::printf("%7.2f %7.2f  %13.2f  %10.2f\n", x, y, walk_and_jump.distance(x, y), body.distance(x, y, problem.start.theta));
  }
}

int usage(const char* self) {
  std::cerr << "usage: " << self << " MAP --problem PROBLEM.txt [time_limit_s]\n"
            << "       " << self << " MAP start_x start_y start_yaw_deg goal_x goal_y goal_yaw_deg [time_limit_s]\n"
            << "       " << self << " MAP --probe sole_x sole_y sole_yaw_deg left|right\n"
            << "options: --median R (filter the map as the node does), --special-margin M (m)\n";
  return 2;
}

/// Removes "--name value" from argv; the value, or "" when absent.
std::string take_option(int& argc, char** argv, const std::string& name) {
  for (int i = 2; i + 1 < argc; ++i) {
    if (argv[i] != name) continue;
    const std::string value = argv[i + 1];
    for (int j = i; j + 2 < argc; ++j) argv[j] = argv[j + 2];
    argc -= 2;
    return value;
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string median = take_option(argc, argv, "--median"), special_margin = take_option(argc, argv, "--special-margin");
  if (argc < 3) return usage(argv[0]);
  const std::string mode = argv[2];
  std::string error;
  const auto grid = humanav::grid::read_height_dump(argv[1], &error);
  if (!grid) {
    std::cerr << error << "\n";
    return 2;
  }
  const int median_radius = median.empty() ? 0 : std::atoi(median.c_str());
  const TerrainMap map =
      TerrainMap::from(median_radius > 0 ? humanav::grid::median_filtered(*grid, median_radius, 2 * median_radius + 1) : *grid);
  if (const auto bad = validate_terrain(map, {}); !bad.empty()) {
    std::cerr << "unusable heightmap: " << bad << "\n";
    return 2;
  }
  PlanningProblem problem;
  int time_arg = 8;
  if (mode == "--problem" && argc >= 4) {
    const auto read = read_problem(argv[3], &error);
    if (!read) {
      std::cerr << error << "\n";
      return 2;
    }
    problem = *read;
    time_arg = 4;
  } else if (mode == "--probe" && argc >= 7) {
    problem.level_tolerance = kCameraMapLevelTolerance;
  } else if (argc >= 8) {
    problem.start = {std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4]) * kDeg};
    problem.goal = {std::atof(argv[5]), std::atof(argv[6]), std::atof(argv[7]) * kDeg};
    problem.level_tolerance = kCameraMapLevelTolerance;
  } else {
    return usage(argv[0]);
  }
  if (argc > time_arg && mode != "--probe") problem.options.time_limit = std::atof(argv[time_arg]);
  if (!special_margin.empty()) problem.options.special_footprint_grow = std::atof(special_margin.c_str());
  ActionSet::Options actions;
  actions.level_tolerance = problem.level_tolerance;
  const IhmSet ihms = load_or_generate_ihms(default_ihm_cache_path());
  const FootstepPlanner planner(ActionSet::nao(actions), ihms, problem.options);
  if (mode == "--probe") return probe(planner, map, argv);
  if (std::getenv("HUMANAV_FSP_PROFILE_HEURISTIC")) print_heuristic_profile(planner, map, problem);
  return plan(planner, map, problem);
}

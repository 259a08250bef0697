// Thesis 5.5.1 / Table 5.1: random 2.5 x 2.5 m heightmaps at 4 mm with bars, platforms and
// blocks; start/goal pairs 1.5-3.0 m apart where the robot can stand; ARA* (eps 8 -> 1) with the
// Dijkstra and the Euclidean heuristic, the planar-steps-only planner, and the optimal cost (A*,
// eps = 1, cached per seed). One 10 s ARA* run per heuristic gives both limits: the solution it
// holds at 5 s is exactly what a 5 s run returns (the search is deterministic).
#include <humanav/footstep_planner/ihm_generator.hpp>
#include <humanav/footstep_planner/planner.hpp>

#include "../../footstep_planner/world_heightmap.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <sstream>

using namespace humanav::footstep_planner;
using humanav::geometry::Pose2;

namespace {

struct Problem {
  int map = 0, index = 0;
  Pose2 start, goal;
};

/// Fills a rotated rectangle (centre, size, yaw) with height z.
void fill_rotated(TerrainMap& m, double cx, double cy, double length, double width, double yaw, float z) {
  const double c = std::cos(yaw), s = std::sin(yaw), r = 0.5 * std::hypot(length, width);
  for (int iy = std::max(0, m.cell_y(cy - r)); iy <= std::min(m.height - 1, m.cell_y(cy + r)); ++iy)
    for (int ix = std::max(0, m.cell_x(cx - r)); ix <= std::min(m.width - 1, m.cell_x(cx + r)); ++ix) {
      const double dx = m.centre_x(ix) - cx, dy = m.centre_y(iy) - cy;
      if (std::abs(c * dx + s * dy) <= 0.5 * length && std::abs(-s * dx + c * dy) <= 0.5 * width)
        m.at(ix, iy) = std::max(m.at(ix, iy), z);
    }
}

/// Bars the robot can step over (the simulated step-over clears bars up to ~5 cm wide and 6 cm
/// high), platforms it can climb (2-6 cm), and blocks it must walk around.
TerrainMap random_map(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  TerrainMap m = TerrainMap::flat(2.5, 2.5, 0.004);
  auto where = [&] { return 0.2 + 2.1 * u(rng); };
  auto yaw = [&] { return u(rng) < 0.5 ? (u(rng) < 0.5 ? 0.0 : M_PI / 2) : M_PI * u(rng); };
  for (int i = 0; i < 3; ++i)   // platforms
    fill_rotated(m, where(), where(), 0.4 + 0.4 * u(rng), 0.4 + 0.4 * u(rng), yaw(), static_cast<float>(0.02 + 0.04 * u(rng)));
  for (int i = 0; i < 5; ++i)   // bars
    fill_rotated(m, where(), where(), 0.4 + 0.8 * u(rng), 0.015 + 0.025 * u(rng), yaw(), static_cast<float>(0.02 + 0.04 * u(rng)));
  for (int i = 0; i < 6; ++i)   // blocks
    fill_rotated(m, where(), where(), 0.05 + 0.25 * u(rng), 0.05 + 0.25 * u(rng), yaw(), static_cast<float>(0.1 + 0.2 * u(rng)));
  return m;
}

/// Whether the robot standing at `centre` can take any action (the planner's start states: either
/// foot the stance, feet together). A start it can stand at but not leave is no problem (seed 2
/// map 3 problem 8: "no path" after the 2 start states).
bool can_move(const TerrainMap& map, const TerrainIndex& index, const FootstepPlanner& planner, const Pose2& centre) {
  double z = 0;
  if (planner.standing_problem(map, centre, &z)) return false;
  for (Foot f : {Foot::right, Foot::left}) {
    const FootState s{humanav::geometry::compose(centre, {0, f == Foot::right ? -0.0475 : 0.0475, 0}), f, Context::together, z};
    for (int a : planner.actions().allowed(Context::together))
      if (planner.successor(map, index, s, a)) return true;
  }
  return false;
}

std::vector<Problem> random_problems(const TerrainMap& map, const FootstepPlanner& planner, int map_index, int count,
                                     std::mt19937& rng) {
  const TerrainIndex index(map);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Problem> out;
  auto pose = [&] { return Pose2{0.2 + 2.1 * u(rng), 0.2 + 2.1 * u(rng), M_PI * (2 * u(rng) - 1)}; };
  // the problems of the first benchmark (seed 1): connected in the plain Dijkstra graph
  auto params = planner.heuristic_params();
  params.walk_and_jump = false;
  for (int attempt = 0; attempt < 100000 && static_cast<int>(out.size()) < count; ++attempt) {
    Problem p{map_index, static_cast<int>(out.size()), pose(), pose()};
    const double d = std::hypot(p.goal.x - p.start.x, p.goal.y - p.start.y);
    if (d < 1.5 || d > 3.0) continue;
    if (planner.standing_problem(map, p.start) || planner.standing_problem(map, p.goal)) continue;
    if (!can_move(map, index, planner, p.start)) {
      std::printf("map %d: a start the robot cannot leave skipped (%.3f, %.3f)\n", map_index, p.start.x, p.start.y);
      continue;
    }
    // the two must be connected (thesis: every problem was solvable)
    const DijkstraHeuristic reach(map, p.goal.x, p.goal.y, planner.options().goal_position_tolerance, params);
    if (!std::isfinite(reach.distance(p.start.x, p.start.y))) continue;
    out.push_back(p);
  }
  return out;
}

double cost_at(const PlanResult& r, double t, bool wall = false) {
  double best = -1;
  for (const auto& s : r.solutions)
    if ((wall ? s.wall_s : s.time_s) <= t) best = s.cost;
  return best;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? NAN : s / v.size();
}

double stddev(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return v.size() < 2 ? 0 : std::sqrt(s / (v.size() - 1));
}

void draw(const TerrainMap& map, const std::vector<std::pair<Problem, PlanResult>>& plans, const std::string& path) {
  cv::Mat img(map.height, map.width, CV_8UC3);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const float h = map.at(x, y);
      const int g = 255 - static_cast<int>(std::clamp(h / 0.3f, 0.f, 1.f) * 200) - (h > 0.001f ? 30 : 0);
      img.at<cv::Vec3b>(map.height - 1 - y, x) = cv::Vec3b(g, g, g);
    }
  auto px = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - map.origin_x) / map.resolution), map.height - 1 - static_cast<int>((y - map.origin_y) / map.resolution));
  };
  const EngineLimits l;
  for (const auto& [p, r] : plans) {
    for (const auto& s : r.steps()) {
      std::vector<cv::Point> quad;
      for (const Eigen::Vector2d& c : humanav::robot::footprint_corners(l.foot, s.foot, s.pose, 0.0)) quad.push_back(px(c.x(), c.y()));
      const cv::Scalar colour = s.kind == ActionKind::planar ? (s.foot == Foot::left ? cv::Scalar(200, 80, 0) : cv::Scalar(0, 140, 0))
                                                             : cv::Scalar(0, 0, 220);
      cv::polylines(img, quad, true, colour, 1, cv::LINE_AA);
    }
    cv::circle(img, px(p.start.x, p.start.y), 8, cv::Scalar(0, 160, 0), 2);
    cv::drawMarker(img, px(p.goal.x, p.goal.y), cv::Scalar(0, 0, 200), cv::MARKER_CROSS, 18, 2);
  }
  cv::imwrite(path, img);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("footstep planner benchmark (thesis Table 5.1)");
  uint32_t seed = 1;
  int maps = 10, problems = 10, pictures = 3;
  double long_limit = 10, short_limit = 5, optimal_limit = 300;
  std::string output = "bench-results/footsteps.json", cache_dir = "bench-results/cache";
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);   // the script passes defaults first
  app.add_option("--seed", seed, "generates the maps and problems");
  app.add_option("--maps", maps, "random heightmaps");
  app.add_option("--problems", problems, "start/goal pairs per map");
  app.add_option("--limit", long_limit, "long time limit (s)");
  app.add_option("--short-limit", short_limit, "short time limit (s)");
  app.add_option("--optimal-limit", optimal_limit, "cap of the optimal A* per problem (s); unfinished: excluded");
  app.add_option("--output", output);
  app.add_option("--cache", cache_dir, "optimal costs per seed are kept here");
  app.add_option("--pictures", pictures, "maps drawn with their plans");
  bool optimal_only = false, summarize = false, cpu_time = false;
  std::vector<int> only_maps;
  int only_problem = -1;
  std::vector<std::string> planners = {"dijkstra", "euclid", "planar"};
  app.add_option("--only-map", only_maps, "plan only on these maps (the others are still generated: same problems)")
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_option("--only-problem", only_problem, "plan only this problem of each map");
  app.add_option("--planners", planners, "which runs: dijkstra euclid planar (profiling; the table needs all three)");
  app.add_flag("--cpu-time", cpu_time, "limits and times in the planning thread's CPU time (a loaded machine)");
  app.add_flag("--optimal-only", optimal_only, "only compute the missing optimal costs (A*, eps = 1, --optimal-limit) into the cache");
  app.add_flag("--summarize", summarize, "no planning: the table from the last run's per-problem results and the cached optimal costs");
  bool eager = false, body_aware = false, plain_dijkstra = false, no_goal_heading = false;
  app.add_flag("--plain-dijkstra", plain_dijkstra, "the Dijkstra heuristic without walk regions and jumps (comparison)");
  app.add_flag("--no-goal-heading", no_goal_heading, "h without the turn to the goal's heading (comparison)");
  app.add_flag("--eager-collision-checks", eager, "IHM tests when successors are generated (the baseline of lazy checks)");
  app.add_flag("--body-aware-heuristic", body_aware, "the Dijkstra heuristic over (cell, heading) where the body core fits");
  PlannerOptions base;
  app.add_option("--planar-toe-heel-margin", base.planar_toe_heel_grow,
                 "m a planar step's footprint check looks beyond its toe and heel (PlannerOptions::planar_toe_heel_grow)");
  double passage_width = 0;
  app.add_option("--passage", passage_width,
                 "only the clutter course's passage (start 0.6 m before it, goal beyond), slot widened to this width (m; 0.22: the world's)");
  CLI11_PARSE(app, argc, argv);

  std::string note;
  const IhmSet ihms = load_or_generate_ihms(cache_dir + "/ihm_v3.bin", &note);
  std::cout << note << "\n";
  base.time_limit = long_limit;
  if (passage_width > 0) {   // the narrow passage of components/sim/worlds/clutter_course.yaml
    const TerrainMap map = worlds::clutter_passage_map(passage_width);
    PlannerOptions o = base;
    o.cpu_time_limit = cpu_time;
    o.time_limit = short_limit;
    o.lazy_collision_checks = !eager;
    o.body_aware_heuristic = body_aware;
    const auto r = FootstepPlanner(ActionSet::nao(), ihms, o).plan(map, {3.8, 1.0, 0}, {5.1, 1.0, 0});
    std::printf("passage %.2f m: %s %s first solution %.3f s (%zu expansions), cost %.2f, eps %.2f\n", passage_width,
                status_name(r.status), r.reason.c_str(), r.first_solution_s, r.first_solution_expansions, r.cost, r.epsilon);
    for (const auto& s : r.steps())
      if (s.pose.x > 4.3 && s.pose.x < 4.8) std::printf("  %s %s sole (%.3f, %.3f) yaw %.0f deg\n", step_action_name(s.kind), foot_name(s.foot), s.pose.x, s.pose.y, s.pose.theta * 180 / M_PI);
    return r.ok() ? 0 : 1;
  }
  base.cpu_time_limit = cpu_time;
  base.lazy_collision_checks = !eager;
  base.body_aware_heuristic = body_aware;
  base.walk_and_jump_heuristic = !plain_dijkstra;
  base.goal_heading_heuristic = !no_goal_heading;
  ActionSet::Options planar_opts;
  planar_opts.planar_only = true;

  // optimal costs cached per seed and robot motion: "map problem cost". The motion fingerprint
  // (actions, gait, IHM options) is part of the name: a changed action set has other optima.
  char motion[17];
  std::snprintf(motion, sizeof motion, "%016llx", static_cast<unsigned long long>(ihms.motion()));
  const std::string optimal_path = cache_dir + "/footsteps_optimal_seed" + std::to_string(seed) + "_" +
                                   std::to_string(maps) + "x" + std::to_string(problems) + "_" + motion + ".txt";
  std::map<std::pair<int, int>, double> optimal;
  {
    std::ifstream in(optimal_path);
    int m, p;
    double c;
    while (in >> m >> p >> c) optimal[{m, p}] = c;
  }

  std::mt19937 rng(seed);
  // What the table needs of each run: the first solution's time and the cost held at each limit.
  struct RunSummary {
    double first = -1, cost_short = -1, cost_long = -1, epsilon = 0;
    // the same in wall-clock time (equal to the above without --cpu-time)
    double first_wall = -1, cost_short_wall = -1, cost_long_wall = -1;
  };
  struct Row {
    Problem p;
    double optimal = -1;
    std::map<std::string, RunSummary> runs;
  };
  auto summary_of = [&](const PlanResult& r) {
    const double first_wall = r.ok() && !r.solutions.empty() ? r.solutions.front().wall_s : -1;
    return RunSummary{r.ok() ? r.first_solution_s : -1, cost_at(r, short_limit), cost_at(r, long_limit), r.ok() ? r.epsilon : 0,
                      first_wall, cost_at(r, short_limit, true), cost_at(r, long_limit, true)};
  };
  std::vector<Row> rows;
  std::filesystem::create_directories(std::filesystem::path(output).parent_path());
  std::filesystem::create_directories(cache_dir);
  const std::string png_base = output.substr(0, output.rfind('.'));
  // per-problem results ("map problem" then first, cost at the short / long limit, final eps for
  // dijkstra, euclid, planar): --summarize rebuilds the table from it with later optimal costs
  const std::string runs_path = png_base + "_runs_seed" + std::to_string(seed) + "_" + std::to_string(maps) + "x" +
                                std::to_string(problems) + ".txt";
  const char* kRuns[] = {"dijkstra", "euclid", "planar"};
  if (summarize) {
    std::ifstream file(runs_path);
    std::string line;
    while (std::getline(file, line)) {
      std::istringstream in(line);
      Row row;
      if (!(in >> row.p.map >> row.p.index)) continue;
      for (const char* h : kRuns) {
        auto& r = row.runs[h];
        in >> r.first >> r.cost_short >> r.cost_long >> r.epsilon;
      }
      for (const char* h : kRuns) {   // wall-clock columns (older files: none, the CPU ones stand in)
        auto& r = row.runs[h];
        if (!(in >> r.first_wall >> r.cost_short_wall >> r.cost_long_wall))
          r.first_wall = r.first, r.cost_short_wall = r.cost_short, r.cost_long_wall = r.cost_long;
      }
      auto it = optimal.find({row.p.map, row.p.index});
      row.optimal = it == optimal.end() ? -1 : it->second;
      rows.push_back(row);
    }
    std::printf("%zu problems read from %s\n", rows.size(), runs_path.c_str());
  }
  if (!summarize && !optimal_only) std::ofstream(runs_path, std::ios::trunc);
  for (int mi = 0; mi < maps && !summarize; ++mi) {
    const TerrainMap map = random_map(rng);
    const FootstepPlanner dijkstra(ActionSet::nao(), ihms, base);
    const auto list = random_problems(map, dijkstra, mi, problems, rng);
    std::vector<std::pair<Problem, PlanResult>> drawn;
    for (const auto& p : list) {
      if ((!only_maps.empty() && std::find(only_maps.begin(), only_maps.end(), mi) == only_maps.end()) ||
          (only_problem >= 0 && p.index != only_problem))
        continue;
      Row row;
      row.p = p;
      auto astar = [&] {
        PlannerOptions a = base;
        a.initial_epsilon = 1.0;
        a.time_limit = optimal_limit;
        const auto r = FootstepPlanner(ActionSet::nao(), ihms, a).plan(map, p.start, p.goal);
        const double cost = r.ok() && r.epsilon == 1.0 ? r.cost : -1;
        optimal[{mi, p.index}] = cost;
        std::ofstream(optimal_path, std::ios::app) << mi << " " << p.index << " " << cost << "\n";
        return cost;
      };
      if (optimal_only) {
        auto it = optimal.find({mi, p.index});
        const double cost = it != optimal.end() && it->second > 0 ? it->second : astar();
        std::printf("map %d problem %d optimal %.2f\n", mi, p.index, cost);
        std::fflush(stdout);
        continue;
      }
      PlannerOptions o = base;
      std::map<std::string, PlanResult> results;
      auto wanted = [&](const char* run) { return std::find(planners.begin(), planners.end(), run) != planners.end(); };
      for (auto h : {HeuristicKind::dijkstra, HeuristicKind::euclidean}) {
        o.heuristic = h;
        if (wanted(heuristic_name(h))) results[heuristic_name(h)] = FootstepPlanner(ActionSet::nao(), ihms, o).plan(map, p.start, p.goal);
      }
      o.heuristic = HeuristicKind::dijkstra;
      if (wanted("planar")) results["planar"] = FootstepPlanner(ActionSet::nao(planar_opts), ihms, o).plan(map, p.start, p.goal);
      for (const char* h : kRuns) row.runs[h] = summary_of(results[h]);
      // An ARA* run that completed its eps = 1 iteration found the optimal cost (that iteration is
      // A* with eps = 1, started from the earlier iterations' g-values): no separate A* needed.
      double completed = -1;
      for (const char* h : {"dijkstra", "euclid"}) {
        // not with the walk-and-jump Dijkstra: it may overestimate (docs), so its eps = 1 is no proof
        if (std::string(h) == "dijkstra" && base.walk_and_jump_heuristic) continue;
        const auto& r = results[h];
        if (r.ok() && r.epsilon == 1.0 && (completed < 0 || r.cost < completed)) completed = r.cost;
      }
      if (auto it = optimal.find({mi, p.index}); it != optimal.end() && (it->second > 0 || completed < 0)) {
        row.optimal = it->second;
      } else if (completed > 0) {
        row.optimal = completed;
        optimal[{mi, p.index}] = row.optimal;
        std::ofstream(optimal_path, std::ios::app) << mi << " " << p.index << " " << row.optimal << "\n";
      } else if (optimal_limit > 0) {
        row.optimal = astar();
      }
      {
        std::ofstream out(runs_path, std::ios::app);
        out << mi << " " << p.index;
        for (const char* h : kRuns) {
          const auto& r = row.runs[h];
          out << " " << r.first << " " << r.cost_short << " " << r.cost_long << " " << r.epsilon;
        }
        for (const char* h : kRuns) {
          const auto& r = row.runs[h];
          out << " " << r.first_wall << " " << r.cost_short_wall << " " << r.cost_long_wall;
        }
        out << "\n";
      }
      const auto& d = results["dijkstra"];
      const auto& e = results["euclid"];
      std::printf("map %d problem %d  %.2f m  dijkstra %s first %.3f s (%zu exp) cost %.2f / %.2f eps %.2f (%zu states) | euclid %s first %.3f s cost %.2f / %.2f eps %.2f (%zu states) | planar %s | optimal %.2f\n",
                  mi, p.index, std::hypot(p.goal.x - p.start.x, p.goal.y - p.start.y), status_name(d.status),
                  d.first_solution_s, d.first_solution_expansions, row.runs["dijkstra"].cost_short, d.cost, d.epsilon, d.expansions, status_name(e.status),
                  e.first_solution_s, row.runs["euclid"].cost_short, e.cost, e.epsilon, e.expansions,
                  status_name(results["planar"].status), row.optimal);
      std::fflush(stdout);
      if (mi < pictures) drawn.emplace_back(p, d);
      rows.push_back(std::move(row));
    }
    if (mi < pictures && !optimal_only) draw(map, drawn, png_base + "_map" + std::to_string(mi) + ".png");
  }
  if (optimal_only) return 0;

  // Table 5.1
  std::ostringstream json;
  json << "{\n  \"seed\": " << seed << ",\n  \"problems\": " << rows.size() << ",\n  \"maps\": " << maps << ",\n";
  json << "  \"clock\": \"" << (cpu_time ? "thread_cpu" : "wall") << "\",\n";
  std::printf("\n%-10s %-6s %-9s %-22s %-20s\n", "heuristic", "limit", "success", "t_first median (mean±sd)", "suboptimality mean±sd");
  for (const char* h : {"dijkstra", "euclid"})
    for (double limit : {long_limit, short_limit}) {
      int solved = 0;
      std::vector<double> first, ratio, to_best, bound;
      for (const auto& r : rows) {
        const auto& run = r.runs.at(h);
        const double c = limit == short_limit ? run.cost_short : run.cost_long;
        if (c < 0) continue;
        ++solved;
        first.push_back(run.first);
        if (r.optimal > 0) ratio.push_back(c / r.optimal);
        // Without the optimum: the best plan any run found is an upper bound of it (so the ratio
        // is a lower bound of the suboptimality), ARA*'s last completed eps an upper bound.
        double best = r.optimal > 0 ? r.optimal : 1e18;
        for (const char* k : kRuns)
          if (r.runs.at(k).cost_long > 0) best = std::min(best, r.runs.at(k).cost_long);
        to_best.push_back(c / best);
        if (limit == long_limit) bound.push_back(run.epsilon);
      }
      const double rate = rows.empty() ? 0 : static_cast<double>(solved) / rows.size();
      const std::string tag = std::to_string(static_cast<int>(limit)) + "s";
      std::printf("%-10s %-6s %-9.2f %.3f (%.3f±%.3f)        %.3f±%.3f (n=%zu)\n", h, tag.c_str(), rate, median(first),
                  mean(first), stddev(first), mean(ratio), stddev(ratio), ratio.size());
      json << "  \"success_rate_" << tag << "_" << h << "\": " << rate << ",\n";
      json << "  \"median_first_solution_s_" << h << "_" << tag << "\": " << median(first) << ",\n";
      json << "  \"mean_first_solution_s_" << h << "_" << tag << "\": " << mean(first) << ",\n";
      json << "  \"suboptimality_" << h << "_" << tag << "\": " << mean(ratio) << ",\n";
      json << "  \"suboptimality_sd_" << h << "_" << tag << "\": " << stddev(ratio) << ",\n";
      json << "  \"suboptimality_n_" << h << "_" << tag << "\": " << ratio.size() << ",\n";
      json << "  \"suboptimality_vs_best_known_" << h << "_" << tag << "\": " << mean(to_best) << ",\n";
      if (limit == long_limit) json << "  \"epsilon_bound_mean_" << h << "_" << tag << "\": " << mean(bound) << ",\n";
      std::printf("%-10s %-6s vs best known plan: %.3f±%.3f%s\n", "", "", mean(to_best), stddev(to_best),
                  limit == long_limit ? (", eps bound mean " + std::to_string(mean(bound))).c_str() : "");
      if (limit == short_limit) json << "  \"median_first_solution_s_" << h << "\": " << median(first) << ",\n";
    }
  // wall clock beside the CPU time (a --cpu-time run on a loaded machine: what a wall limit gives)
  if (cpu_time) {
    std::printf("\nwall clock:\n");
    for (const char* h : {"dijkstra", "euclid"})
      for (double limit : {long_limit, short_limit}) {
        int solved = 0;
        std::vector<double> first, ratio;
        for (const auto& r : rows) {
          const auto& run = r.runs.at(h);
          const double c = limit == short_limit ? run.cost_short_wall : run.cost_long_wall;
          if (c < 0) continue;
          ++solved;
          first.push_back(run.first_wall);
          if (r.optimal > 0) ratio.push_back(c / r.optimal);
        }
        const double rate = rows.empty() ? 0 : static_cast<double>(solved) / rows.size();
        const std::string tag = std::to_string(static_cast<int>(limit)) + "s";
        std::printf("%-10s %-6s %-9.2f %.3f (%.3f±%.3f)        %.3f (n=%zu)\n", h, tag.c_str(), rate, median(first), mean(first),
                    stddev(first), mean(ratio), ratio.size());
        json << "  \"wall_success_rate_" << tag << "_" << h << "\": " << rate << ",\n";
        json << "  \"wall_median_first_solution_s_" << h << "_" << tag << "\": " << median(first) << ",\n";
        json << "  \"wall_suboptimality_" << h << "_" << tag << "\": " << mean(ratio) << ",\n";
      }
    int planar_wall = 0;
    for (const auto& r : rows) planar_wall += r.runs.at("planar").cost_long_wall >= 0;
    json << "  \"wall_planar_only_success_rate_10s\": " << (rows.empty() ? 0.0 : double(planar_wall) / rows.size()) << ",\n";
    std::printf("planar-only success at %.0f s wall: %.2f\n", long_limit, rows.empty() ? 0.0 : double(planar_wall) / rows.size());
  }
  int planar_solved = 0;
  for (const auto& r : rows) planar_solved += r.runs.at("planar").cost_long >= 0;
  const double planar_rate = rows.empty() ? 0 : static_cast<double>(planar_solved) / rows.size();
  std::printf("planar-only success at %.0f s: %.2f (thesis 0.91)\n", long_limit, planar_rate);
  int optimal_known = 0;
  for (const auto& r : rows) optimal_known += r.optimal > 0;
  json << "  \"planar_only_success_rate_10s\": " << planar_rate << ",\n";
  json << "  \"optimal_known\": " << optimal_known << ",\n";
  json << "  \"thesis_suboptimality_dijkstra_5s\": 1.08,\n  \"thesis_suboptimality_dijkstra_10s\": 1.04,\n";
  json << "  \"thesis_first_solution_s_dijkstra_5s\": 0.71,\n  \"thesis_planar_only_success_rate_10s\": 0.91\n}\n";
  std::string text = json.str();   // no NaN in JSON: runs not made or without solutions give null
  for (const std::string nan : {": -nan", ": nan"})
    for (size_t at = text.find(nan); at != std::string::npos; at = text.find(nan, at)) text.replace(at, nan.size(), ": null");
  std::ofstream(output) << text;
  std::cout << "wrote " << output << " and " << png_base << "_map*.png\n";
}

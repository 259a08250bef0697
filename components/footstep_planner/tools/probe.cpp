// Probe: prints the step-over transition from a T posture and why it fails over a bar, and the
// stance positions before a bar of width argv[1] from which a T-step and a step-over pass.
// Usage: humanav_fsp_probe [width height limit heuristic platform_height first_only special_grow]
#include <humanav/footstep_planner/ihm_generator.hpp>
#include <humanav/footstep_planner/planner.hpp>

#include <chrono>
#include <iostream>

using namespace humanav::footstep_planner;

int main(int argc, char** argv) {
  const IhmSet ihms = load_or_generate_ihms(default_ihm_cache_path());
  for (auto key : {IhmKey{12, Context::together, 0}, IhmKey{12, Context::forward, 0}, IhmKey{13, Context::t_posture, 0}}) {
    const auto* m = ihms.find(key);
    for (double x0 : {0.08, 0.10, 0.12, 0.14, 0.16}) {
      double lo = 1e9;
      for (auto& c : m->cells) if (c.x > x0 && c.x < x0 + 0.02 && std::abs(c.y) < 0.3) lo = std::min<double>(lo, c.min_z);
      std::cout << "ihm " << key.action << " " << context_name(key.context) << " x in [" << x0 << "," << x0 + 0.02 << "]: lowest " << lo << "\n";
    }
  }
  PlannerOptions probe_options;   // argv[7]: special_footprint_grow (m) for the T-step + step-over windows below
  if (argc > 7) probe_options.special_footprint_grow = atof(argv[7]);
  const FootstepPlanner planner(ActionSet::nao(), ihms, probe_options);
  TerrainMap map = TerrainMap::flat(2.0, 1.6, 0.004);
  const double bar_x = argc > 1 ? atof(argv[1]) : 1.15, bar_h = argc > 2 ? atof(argv[2]) : 0.06;
  map.fill_box(bar_x - 0.015, 0, bar_x + 0.015, 1.6, bar_h);
  for (FootState t : {FootState{{1.0, 0.8, -M_PI / 2}, Foot::right, Context::t_posture, 0}, FootState{{1.0, 0.8, M_PI / 2}, Foot::left, Context::t_posture, 0}})
  for (int a : {13, 14, 15}) {
    std::string why;
    auto tr = planner.successor(map, TerrainIndex(map), t, a, &why);
    if (!tr) { std::cout << a << " fails: " << why << "\n"; continue; }
    for (auto& s : tr->steps) std::cout << a << " " << foot_name(s.foot) << " " << s.pose.x << " " << s.pose.y << " " << s.pose.theta << " z " << s.z << "\n";
  }
  {
    TerrainMap m = TerrainMap::flat(1.4, 1.0, 0.004);
    m.fill_box(0.68, 0, 0.72, 1.0, argc > 5 ? atof(argv[5]) : 0.05f);
    PlannerOptions o;
    o.stop_after_first = argc > 6;
    o.time_limit = argc > 3 ? atof(argv[3]) : 10;
    o.heuristic = argc > 4 && std::string(argv[4]) == "euclid" ? HeuristicKind::euclidean : HeuristicKind::dijkstra;
    const FootstepPlanner p(ActionSet::nao(), ihms, o);
    const auto r = p.plan(m, {0.35, 0.5, 0}, {1.05, 0.5, 0});
    std::cout << status_name(r.status) << " " << r.reason << " exp " << r.expansions << " t " << r.planning_time_s
              << " first " << r.first_solution_s << " cost " << r.cost << " v_max " << p.heuristic_params().v_max
              << " elev " << p.heuristic_params().elevation_cost << "\n";
    for (auto& s : r.solutions) std::cout << "  eps " << s.epsilon << " cost " << s.cost << " at " << s.time_s << "\n";
    for (auto& s : r.steps()) std::cout << "  " << step_action_name(s.kind) << " " << foot_name(s.foot) << " " << s.pose.x << " " << s.pose.y << " " << s.pose.theta << "\n";
  }
  {
    TerrainMap m = TerrainMap::flat(1.4, 1.0, 0.004);
    m.fill_box(0.7 - 0.5 * bar_x, 0, 0.7 + 0.5 * bar_x, 1.0, bar_h);
    const TerrainIndex idx(m);
    for (double x = 0.40; x < 0.62; x += 0.005) {
      FootState s{{x, 0.5, 0.0436}, Foot::right, Context::together, 0};
      std::string why;
      auto t = planner.successor(m, idx, s, 12, &why);
      std::cout << "x " << x << ": ";
      if (!t) { std::cout << why << "\n"; continue; }
      auto o = planner.successor(m, idx, t->to, 13, &why);
      std::cout << (o ? std::string("over ok") : why) << "\n";
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  FootState s{{1.0, 0.8, 0}, Foot::right, Context::forward, 0};
  const TerrainIndex idx(map);
  for (int i = 0; i < 2000; ++i) for (int a : planner.actions().allowed(s.context)) n += planner.successor(map, idx, s, a).has_value();
  std::cout << "successor: " << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / 26000 * 1e6 << " us each (" << n << ")\n";
}

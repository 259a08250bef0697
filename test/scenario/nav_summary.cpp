// humanav_nav_summary: bench-results/nav.json and the table of ./humanav bench nav from the
// per-run JSON files of humanav_nav_scenario and the timing JSON of humanav_bench_nav_timing.
//   humanav_nav_summary --output nav.json --timing timing.json --seed 1 label=run.json ...
// Labels starting with "repeat" are also aggregated as the repeated Scenario-1 runs. Exit code 1
// when a run missed its goal, collided, or its localization error is over the limits.
#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace {

struct Run {
  std::string label, file;
  YAML::Node data;
  double mean = NAN, max = NAN;
  bool reached = false;
  int collisions = -1;
};

double number(const YAML::Node& n) { return n && !n.IsNull() ? n.as<double>() : NAN; }

std::string num(double v, int precision = 3) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"humanav_nav_summary: nav.json and the table of ./humanav bench nav"};
  std::string output, timing;
  int seed = 1;
  std::vector<std::string> runs_in;
  app.add_option("--output", output, "nav.json")->required();
  app.add_option("--timing", timing, "humanav_bench_nav_timing --json output");
  app.add_option("--seed", seed, "the bench's seed");
  app.add_option("runs", runs_in, "label=run.json ...");
  CLI11_PARSE(app, argc, argv);

  const double kMeanLimit = 0.05, kMaxLimit = 0.20;   // issue 5 targets
  std::vector<Run> runs;
  for (const auto& arg : runs_in) {
    Run r;
    const auto eq = arg.find('=');
    r.label = eq == std::string::npos ? arg : arg.substr(0, eq);
    r.file = eq == std::string::npos ? arg : arg.substr(eq + 1);
    try {
      r.data = YAML::LoadFile(r.file);   // JSON is YAML
      r.mean = number(r.data["localization_error_mean_m"]);
      r.max = number(r.data["localization_error_max_m"]);
      r.reached = r.data["reached_goal"].as<bool>();
      r.collisions = r.data["body_collisions"].as<int>();
    } catch (const std::exception& e) {
      std::cerr << "humanav_nav_summary: " << r.file << ": " << e.what() << " (run counted as failed)\n";
    }
    runs.push_back(r);
  }

  bool ok = true, all_reached = true;
  int total_collisions = 0;
  std::cout << "\nNavigation scenarios (issue 5 targets: goal reached, 0 body collisions, localization error mean <= "
            << kMeanLimit << " m, max <= " << kMaxLimit << " m)\n";
  std::cout << std::left << std::setw(22) << "run" << std::setw(8) << "seed" << std::setw(9) << "reached" << std::setw(12)
            << "collisions" << std::setw(11) << "err mean" << std::setw(10) << "err max" << std::setw(9) << "replans"
            << std::setw(10) << "sim s" << "outcome\n";
  std::ostringstream scen;
  double repeat_sum = 0, repeat_max = 0;
  int repeat_n = 0, repeat_reached = 0, repeat_collisions = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    const bool pass = r.reached && r.collisions == 0 && r.mean <= kMeanLimit && r.max <= kMaxLimit;
    ok = ok && pass;
    all_reached = all_reached && r.reached;
    total_collisions += std::max(0, r.collisions);
    std::string outcome = "run failed to produce results";
    if (r.data && r.data["outcomes"] && r.data["outcomes"].size() > 0)
      outcome = r.data["outcomes"][r.data["outcomes"].size() - 1].as<std::string>();
    std::cout << std::setw(22) << r.label << std::setw(8) << (r.data ? r.data["seed"].as<std::string>() : "?") << std::setw(9)
              << (r.reached ? "yes" : "NO") << std::setw(12) << r.collisions << std::setw(11) << num(r.mean) << std::setw(10)
              << num(r.max) << std::setw(9) << (r.data ? r.data["replans"].as<std::string>() : "?") << std::setw(10)
              << (r.data ? r.data["sim_duration_s"].as<std::string>() : "?") << outcome << (pass ? "" : "  <-- target missed")
              << "\n";
    scen << (i ? ",\n" : "") << "    " << quoted(r.label) << ": {\"file\": " << quoted(r.file)
         << ", \"reached_goal\": " << (r.reached ? "true" : "false") << ", \"body_collisions\": " << r.collisions
         << ", \"localization_error_mean_m\": " << num(r.mean) << ", \"localization_error_max_m\": " << num(r.max);
    if (r.data)
      for (const char* k : {"seed", "goals", "goals_reached", "replans", "falls", "path_length_m", "sim_duration_s", "wall_duration_s"})
        if (r.data[k]) scen << ", " << quoted(k) << ": " << r.data[k].as<std::string>();
    scen << ", \"outcome\": " << quoted(outcome) << ", \"plot\": " << quoted(r.file.substr(0, r.file.rfind('.')) + ".png") << "}";
    if (r.label.rfind("repeat", 0) == 0) {
      ++repeat_n;
      repeat_sum += std::isfinite(r.mean) ? r.mean : 0;
      repeat_max = std::max(repeat_max, std::isfinite(r.max) ? r.max : 0);
      repeat_reached += r.reached;
      repeat_collisions += std::max(0, r.collisions);
    }
  }

  std::ostringstream tim;
  if (!timing.empty()) {
    try {
      const YAML::Node t = YAML::LoadFile(timing);
      std::cout << "\nPer-update costs (thread CPU time, medians; targets: insertion <= 30 ms, projection + distance "
                   "transform <= 10 ms, A* on the lab map <= 50 ms)\n";
      const std::vector<std::pair<std::string, std::string>> rows = {
          {"cloud_insert_ms_median", "insert one 320x240 cloud"},
          {"cloud_insert_baseline_ms_median", "  ... baseline: every voxel via updateNode"},
          {"cloud_insert_full_ms_median", "  ... every pixel (stride 1)"},
          {"projection_and_distance_transform_ms_median", "projection + distance transform"},
          {"astar_lab_ms_median", "A* across the lab map"}};
      for (const auto& [k, what] : rows)
        if (t[k]) std::cout << "  " << std::setw(46) << what << std::setw(10) << num(t[k].as<double>(), 2) << "ms\n";
      size_t i = 0;
      for (auto it = t.begin(); it != t.end(); ++it, ++i)
        tim << (i ? ",\n" : "") << "    " << quoted(it->first.as<std::string>()) << ": " << it->second.as<std::string>();
    } catch (const std::exception& e) {
      std::cerr << "humanav_nav_summary: timing " << timing << ": " << e.what() << "\n";
    }
  }
  if (repeat_n)
    std::cout << "\nScenario 1 repeated " << repeat_n << " times: " << repeat_reached << " reached, " << repeat_collisions
              << " collisions, mean error " << num(repeat_sum / repeat_n) << " m, max " << num(repeat_max) << " m\n";

  std::ofstream f(output);
  f << "{\n  \"seed\": " << seed << ",\n  \"all_reached_goal\": " << (all_reached ? "true" : "false")
    << ",\n  \"total_body_collisions\": " << total_collisions << ",\n  \"all_targets_met\": " << (ok ? "true" : "false")
    << ",\n  \"targets\": {\"localization_error_mean_m\": " << kMeanLimit << ", \"localization_error_max_m\": " << kMaxLimit
    << ", \"body_collisions\": 0, \"cloud_insert_ms\": 30, \"projection_and_distance_transform_ms\": 10, \"astar_lab_ms\": 50}"
    << ",\n  \"scenarios\": {\n" << scen.str() << "\n  }";
  if (repeat_n)
    f << ",\n  \"scenario1_repeats\": {\"runs\": " << repeat_n << ", \"reached_goal\": " << repeat_reached
      << ", \"body_collisions\": " << repeat_collisions << ", \"localization_error_mean_m\": " << num(repeat_sum / repeat_n)
      << ", \"localization_error_max_m\": " << num(repeat_max) << "}";
  f << ",\n  \"timing\": {\n" << tim.str() << "\n  }\n}\n";
  std::cout << "\nwrote " << output << (ok ? "" : " (some targets missed)") << "\n";
  return ok ? 0 : 1;
}

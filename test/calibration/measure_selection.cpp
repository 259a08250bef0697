// Measures, on the synthetic Nao at the thesis' scale (3000 postures), what the unit tests
// only sample: selection time on one core, and the validation RMSE of 25 selected postures
// against all postures and against random ones. Not a test (it takes ~20 s per index); the
// numbers in docs/calibration.md come from here. The benchmark on rendered images comes
// with the simulator.
//
//   calibration_measure_selection [--seed N] [--postures 25] [--index DANE] [--shortlist 0]
//                                 [--scaling pool|per_set]

#include "synthetic_robot.hpp"

#include <humanav/calibration/selection.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <ctime>

using namespace humanav::calibration;
using namespace humanav::calibration::test;

namespace {

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

/// Mean validation RMSE of a set of postures over noise realisations: the quality of the
/// design itself, without the luck of one noise draw.
double design_quality(const SyntheticRobot& robot, const std::vector<Posture>& postures,
                      const std::vector<Observation>& validation, int repetitions) {
  double sum = 0;
  for (int k = 0; k < repetitions; ++k) {
    SolveOptions options;
    options.compute_covariance = false;
    const auto fit = calibrate(robot.model, robot.observe(postures, 0.3, 1000 + k), robot.nominal, options);
    sum += rmse_px(robot.model, fit.parameters, validation);
  }
  return sum / repetitions;
}

std::vector<Posture> postures_of(const Pool& pool, const std::vector<int>& indices) {
  std::vector<Posture> out;
  for (int i : indices) out.push_back(pool.postures[i]);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Selection time and quality on the synthetic Nao"};
  int seed = 1, size = 25, shortlist = 0;
  std::string indices = "D", scaling = "pool";
  app.add_option("--seed", seed, "Robot and pool seed");
  app.add_option("--postures", size, "N*");
  app.add_option("--index", indices, "Letters of the indices to run: D A N(AI) E");
  app.add_option("--shortlist", shortlist, "SearchOptions::shortlist for A, NAI, E");
  app.add_option("--scaling", scaling, "pool or per_set")->check(CLI::IsMember({"pool", "per_set"}));
  CLI11_PARSE(app, argc, argv);

  const SyntheticRobot robot(seed);
  PoolConfig config;
  config.seed = seed + 100;
  double start = cpu_seconds();
  const Pool pool = generate_pool(robot.model, robot.nominal, config);
  std::printf("pool: %zu postures, %.2f s cpu\n", pool.postures.size(), cpu_seconds() - start);
  const auto observations = robot.observe(pool.postures, 0.3, 3);
  config.seed = 99;
  config.postures_per_end_effector = 100;
  const auto validation = robot.observe(generate_pool(robot.model, robot.nominal, config).postures, 0.3, 4);

  start = cpu_seconds();
  const auto all = calibrate(robot.model, observations, robot.nominal);
  std::printf("all %zu postures: validation %.3f px, solve %.2f s cpu\n", observations.size(),
              rmse_px(robot.model, all.parameters, validation), cpu_seconds() - start);

  double random = 0;
  for (int r = 0; r < 5; ++r)
    random += design_quality(robot, postures_of(pool, select_random(static_cast<int>(pool.postures.size()), size, r + 1)),
                             validation, 3) / 5;
  std::printf("random %d: design quality %.3f px\n", size, random);

  for (char letter : indices) {
    const auto index = parse_observability_index(letter == 'N' ? "NAI" : std::string(1, letter));
    if (!index) continue;
    SelectionConfig selection;
    selection.index = *index;
    selection.target_postures = size;
    selection.search.shortlist = shortlist;
    selection.search.scaling = scaling == "pool" ? ColumnScaling::pool : ColumnScaling::per_set;
    start = cpu_seconds();
    const auto result = select_postures(robot.model, pool.postures, robot.nominal, selection,
                                        [&](int q) { return MeasureOutcome::ok(observations[q]); });
    const double cpu = cpu_seconds() - start;
    std::printf("O_%s: %.2f s cpu (%.2f s wall), validation %.3f px, joint offsets %.3f deg RMS, design quality %.3f px\n",
                to_string(*index).c_str(), cpu, result.seconds,
                rmse_px(robot.model, result.calibration.parameters, validation),
                robot.joint_offset_rms_error_deg(result.calibration.parameters),
                design_quality(robot, postures_of(pool, result.selected), validation, 8));
    const auto& k = result.calibration.parameters.intrinsics;
    const auto& t = robot.true_intrinsics;
    std::printf("  intrinsics error: fx %.2f %% fy %.2f %% cx %.2f %% cy %.2f %% kappa %.4f vs %.4f (%.1f %%)\n",
                100 * (k.fx / t.fx - 1), 100 * (k.fy / t.fy - 1), 100 * (k.cx / t.cx - 1), 100 * (k.cy / t.cy - 1),
                k.kappa, t.kappa, 100 * (k.kappa / t.kappa - 1));
    if (result.selected.size() >= 60) {
      SolveOptions options;
      start = cpu_seconds();
      const auto fit = calibrate(robot.model, result.observations, robot.nominal, options);
      std::printf("  solve of the %zu selected from the nominal model: %.3f s cpu, %d iterations\n",
                  result.observations.size(), cpu_seconds() - start, fit.iterations);
    }
  }
  return 0;
}

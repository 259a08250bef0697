// ./humanav bench calibration: the whole-body self-calibration (thesis ch. 2) evaluated as in
// 2.3 on a database recorded in the simulator through the real render-and-detect path, plus the
// error of every recovered parameter against the simulator's true robot. Prints a table, writes
// bench-results/calibration.json and the PNG plots beside it (Figs. 2.4-2.7).
//
//   humanav_bench_calibration [--seed N] [--postures 1200] [--json out.json]
//                             [--save-database db.txt | --load-database db.txt] [--quick]
#include "cross_validation.hpp"
#include "database.hpp"
#include "plots.hpp"

#include <humanav/calibration/camera_calibration.hpp>
#include <humanav/calibration/noise_model.hpp>
#include <humanav/calibration/robot_calibration.hpp>
#include <humanav/sim/simulator.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace cal = humanav::calibration;
namespace bench = humanav::calibration::bench;
namespace sim = humanav::sim;

namespace {

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  int n = 0;
  for (double x : v)
    if (std::isfinite(x)) s += x, ++n;
  return n ? s / n : std::nan("");
}

template <class F>
double median_of(const std::vector<bench::FoldErrors>& errors, F f) {
  std::vector<double> v;
  for (const auto& e : errors) v.push_back(f(e));
  return median(v);
}

double curve_mean(const bench::Curve& c, int size) {
  const int i = c.index_of(size);
  return i < 0 ? std::nan("") : c.mean(i);
}

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string json_curve(const bench::Curve& c) {
  std::string s = "{\"sizes\": [";
  for (size_t i = 0; i < c.sizes.size(); ++i) s += (i ? ", " : "") + std::to_string(c.sizes[i]);
  s += "], \"mean_px\": [";
  for (size_t i = 0; i < c.sizes.size(); ++i) s += (i ? ", " : "") + json_number(c.mean(i));
  s += "], \"stddev_px\": [";
  for (size_t i = 0; i < c.sizes.size(); ++i) s += (i ? ", " : "") + json_number(c.stddev(i));
  return s + "]}";
}

bench::Series series_of(const bench::Curve& c, int colour, bool dashed = false, double x_scale = 1.0) {
  bench::Series s{c.name, {}, {}, {}, colour, dashed};
  for (size_t i = 0; i < c.sizes.size(); ++i) {
    s.x.push_back(c.sizes[i] * x_scale);
    s.mean.push_back(c.mean(i));
    s.stddev.push_back(c.stddev(i));
  }
  return s;
}

/// Fold-median of each recovered parameter's error (the calibration with 60 O_D postures).
struct ErrorSummary {
  std::vector<std::pair<std::string, double>> joints_deg;
  double rms_deg, max_deg, fx_px, fy_px, cx_px, cy_px, kappa, fx_pct, fy_pct, cx_pct, cy_pct, kappa_pct, max_pct,
      camera_mm, camera_deg;
  std::vector<std::pair<std::string, double>> markers_mm;
};

ErrorSummary summarise(const std::vector<bench::FoldErrors>& errors, cal::ParameterErrors bench::FoldErrors::*which) {
  ErrorSummary s;
  auto m = [&](auto f) { return median_of(errors, [&](const bench::FoldErrors& e) { return f(e.*which); }); };
  const auto& first = errors.front().*which;
  for (size_t j = 0; j < first.joint_offsets_deg.size(); ++j)
    s.joints_deg.push_back({first.joint_offsets_deg[j].name, m([&](const cal::ParameterErrors& e) { return e.joint_offsets_deg[j].value; })});
  for (size_t k = 0; k < first.markers_mm.size(); ++k)
    s.markers_mm.push_back({first.markers_mm[k].name, m([&](const cal::ParameterErrors& e) { return e.markers_mm[k].value; })});
  s.rms_deg = m([](const cal::ParameterErrors& e) { return e.joint_offset_rms_deg; });
  s.max_deg = m([](const cal::ParameterErrors& e) { return e.joint_offset_max_deg; });
  s.fx_px = m([](const cal::ParameterErrors& e) { return e.fx_px.value; });
  s.fy_px = m([](const cal::ParameterErrors& e) { return e.fy_px.value; });
  s.cx_px = m([](const cal::ParameterErrors& e) { return e.cx_px.value; });
  s.cy_px = m([](const cal::ParameterErrors& e) { return e.cy_px.value; });
  s.kappa = m([](const cal::ParameterErrors& e) { return e.kappa; });
  s.fx_pct = m([](const cal::ParameterErrors& e) { return e.fx_percent; });
  s.fy_pct = m([](const cal::ParameterErrors& e) { return e.fy_percent; });
  s.cx_pct = m([](const cal::ParameterErrors& e) { return e.cx_percent; });
  s.cy_pct = m([](const cal::ParameterErrors& e) { return e.cy_percent; });
  s.kappa_pct = m([](const cal::ParameterErrors& e) { return e.kappa_percent; });
  s.max_pct = m([](const cal::ParameterErrors& e) { return e.intrinsics_max_percent; });
  s.camera_mm = m([](const cal::ParameterErrors& e) { return e.camera_translation_mm; });
  s.camera_deg = m([](const cal::ParameterErrors& e) { return e.camera_rotation_deg; });
  return s;
}

std::string json_errors(const ErrorSummary& s) {
  std::string out = "{\"joint_offset_rms_deg\": " + json_number(s.rms_deg) + ", \"joint_offset_max_deg\": " +
                    json_number(s.max_deg) + ", \"joint_offsets_deg\": {";
  for (size_t j = 0; j < s.joints_deg.size(); ++j)
    out += (j ? ", \"" : "\"") + s.joints_deg[j].first + "\": " + json_number(s.joints_deg[j].second);
  out += "}, \"fx_px\": " + json_number(s.fx_px) + ", \"fy_px\": " + json_number(s.fy_px) + ", \"cx_px\": " +
         json_number(s.cx_px) + ", \"cy_px\": " + json_number(s.cy_px) + ", \"kappa\": " + json_number(s.kappa) +
         ", \"fx_percent\": " + json_number(s.fx_pct) + ", \"fy_percent\": " + json_number(s.fy_pct) +
         ", \"cx_percent\": " + json_number(s.cx_pct) + ", \"cy_percent\": " + json_number(s.cy_pct) +
         ", \"kappa_percent\": " + json_number(s.kappa_pct) + ", \"intrinsics_max_percent\": " + json_number(s.max_pct) +
         ", \"camera_translation_mm\": " + json_number(s.camera_mm) + ", \"camera_rotation_deg\": " +
         json_number(s.camera_deg) + ", \"markers_mm\": {";
  for (size_t k = 0; k < s.markers_mm.size(); ++k)
    out += (k ? ", \"" : "\"") + s.markers_mm[k].first + "\": " + json_number(s.markers_mm[k].second);
  return out + "}}";
}

void print_errors(const char* what, const ErrorSummary& s) {
  std::printf("  %-22s offsets %.3f deg RMS (max %.3f) | fx %+.2f fy %+.2f cx %+.2f cy %+.2f px (max %.2f %%) | kappa %+.4f "
              "(%.1f %%) | camera %.2f mm %.3f deg | markers",
              what, s.rms_deg, s.max_deg, s.fx_px, s.fy_px, s.cx_px, s.cy_px, s.max_pct, s.kappa, s.kappa_pct, s.camera_mm,
              s.camera_deg);
  for (const auto& [name, mm] : s.markers_mm) std::printf(" %.1f", mm);
  std::printf(" mm\n");
}

std::string camera_only_json(const std::optional<cal::CameraCalibrationResult>& r, const humanav::camera::Intrinsics& t) {
  if (!r) return "null";
  const auto& k = r->intrinsics;
  auto pct = [](double e, double v) { return json_number(100 * std::abs(e - v) / std::abs(v)); };
  return "{\"images_used\": " + std::to_string(r->used_views.size()) + ", \"rmse_px\": " + json_number(r->rmse_px) +
         ", \"fx_percent\": " + pct(k.fx, t.fx) + ", \"fy_percent\": " + pct(k.fy, t.fy) + ", \"cx_percent\": " +
         pct(k.cx, t.cx) + ", \"cy_percent\": " + pct(k.cy, t.cy) + ", \"kappa\": " + json_number(k.kappa) +
         ", \"true_kappa\": " + json_number(t.kappa) + "}";
}

/// --noise-study: one CSV row per observation with its error against the true projection
/// (grading only) and what the noise model predicts from (view of the board, J_q J_q^T).
void write_noise_study(const cal::CalibrationModel& model, const cal::CalibrationParameters& truth, const bench::Database& db,
                       const std::string& path) {
  std::ofstream out(path);
  out << "eef,ex,ey,u,v,distance_m,cos_view,square_px,jjxx,jjxy,jjyy\n";
  const cal::NoiseModel noise;
  for (const auto& entry : db.entries) {
    const cal::Observation& o = entry.observation;
    const Eigen::Vector2d e = o.pixel - cal::predict(model, truth, o.end_effector, o.joints);
    const cal::MarkerView view = cal::predict_marker_view(model, truth, o.end_effector, o.joints, noise.board_square_m);
    const auto Jq = cal::reading_jacobian(model, truth, o.end_effector, o.joints);
    const Eigen::Matrix2d jj = Jq * Jq.transpose();
    out << o.end_effector << "," << e.x() << "," << e.y() << "," << view.pixel.x() << "," << view.pixel.y() << ","
        << view.distance_m << "," << view.cos_view << "," << view.square_px << "," << jj(0, 0) << "," << jj(0, 1) << ","
        << jj(1, 1) << "\n";
  }
  std::printf("wrote %s (%zu observations)\n", path.c_str(), db.entries.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Whole-body self-calibration on the simulated Nao (thesis 2.3)"};
  uint64_t seed = 1;
  bench::RecordOptions record;
  bench::CrossValidationOptions cv;
  std::string json = "bench-results/calibration.json", save, load;
  double camera_hz = 4.0;   // fewer renders while moving: the rendering dominates the recording
  bool quick = false, record_only = false;
  double iid_noise_px = 0;
  std::string noise_study;
  app.add_option("--seed", seed, "simulator seed: draws the true robot (and the pool)");
  app.add_option("--postures", record.postures, "database size, shared by the four end effectors (thesis: 3000)");
  app.add_option("--folds", cv.folds, "cross-validation folds")->check(CLI::Range(2, 20));
  app.add_option("--restarts", cv.restarts, "T of Algorithm 1");
  app.add_option("--camera-hz", camera_hz, "top camera rate while recording (the next image after settling is taken)");
  app.add_option("--json", json, "output JSON (plots beside it)");
  app.add_option("--save-database", save, "write the recorded database here");
  app.add_option("--load-database", load, "evaluate this database instead of recording one");
  app.add_option("--images", record.images, "hand images kept for the camera-only mode (0: none)");
  app.add_flag("--record-only", record_only, "record (and --save-database) only, no evaluation");
  app.add_option("--iid-noise", iid_noise_px,
                 "diagnostic: replace every measurement by the true projection plus i.i.d. Gaussian noise of this "
                 "RMS (px), to separate the selection from the detector's and encoders' posture-dependent errors");
  app.add_option("--noise-study", noise_study,
                 "diagnostic: write each observation's error against the true projection and its predicted view "
                 "and reading Jacobian to this CSV, then stop");
  bool unweighted = false;
  app.add_flag("--unweighted", unweighted,
               "the thesis' unweighted least squares and indices (no per-observation noise model)");
  app.add_option("--encoder-sigma-deg", cv.noise.encoder_sigma_rad, "noise model: sigma of an encoder reading (deg)")
      ->transform([](std::string v) { return std::to_string(std::stod(v) * M_PI / 180.0); });
  app.add_option("--detector-sigma-px", cv.noise.detector_sigma_px,
                 "noise model: detector sigma per axis at the reference square size (px)");
  bool fixed_noise = false;
  app.add_flag("--fixed-noise-model", fixed_noise,
               "use the noise model as given (--encoder-sigma-deg, --detector-sigma-px) instead of re-estimating its "
               "variance components per fold from the training postures");
  bool quadratic_curves = false;
  app.add_flag("--quadratic-curves", quadratic_curves,
               "diagnostic: the selection curves and the all-postures reference with the quadratic loss (2.6)");
  app.add_flag("--outliers-only", cv.outliers_only, "diagnostic: only the outlier experiment (with the O_D 60 sets)");
  app.add_flag("--diagnose-outliers", cv.diagnose_outliers,
               "diagnostic: per robust solve, rejections and the Huber cost at the estimate and at the truth");
  app.add_flag("--quick", quick, "skip the index comparison and the arms/legs experiment");
  auto* postures_option = app.get_option("--postures");
  CLI11_PARSE(app, argc, argv);
  cv.seed = seed;
  cv.noise.enabled = !unweighted;
  cv.estimate_noise = !fixed_noise;
  if (quadratic_curves) cv.curve_loss = cal::Loss::quadratic;
  cv.compare_indices = cv.parts = !quick;

  sim::SimulatorOptions options;
  options.scene = "calibration_stage";
  options.seed = seed;
  options.render_rgbd = false;
  options.render_labels = false;
  options.rates.rgbd_hz = 0;
  options.rates.top_camera_hz = camera_hz;
  sim::Simulator simulator(options);
  const cal::CalibrationModel model(simulator.nominal_model(), cal::CalibrationSetup::nao());
  const cal::CalibrationParameters initial = cal::nominal_parameters(model, simulator.true_robot().nominal_top_camera);
  // Grading only: the true robot in theta's parameterisation (redundant offsets folded in, 2.3).
  const cal::CalibrationParameters truth = cal::from_robot_calibration(model, simulator.true_calibration(), initial.intrinsics);

  bench::Database db;
  if (!load.empty()) {
    db = bench::load_database(load, model);
    if (db.seed != seed) std::fprintf(stderr, "[bench calibration] warning: %s was recorded with seed %lu\n", load.c_str(), db.seed);
    if (postures_option->count() > 0) db = bench::subsample(db, record.postures, static_cast<int>(model.end_effectors().size()));
  } else {
    std::fprintf(stderr, "[bench calibration] recording %d postures (seed %lu)\n", record.postures, seed);
    if (record.images > 0) {
      record.image_folder = (std::filesystem::path(json).parent_path() / "calibration_images").string();
      std::filesystem::remove_all(record.image_folder);
    }
    db = bench::record_database(simulator, model, initial, record);
    if (!save.empty()) bench::save_database(db, save);
  }
  std::printf("database: %zu postures (l_hand %d, r_hand %d, l_foot %d, r_foot %d) of %d attempted, %.0f s sim, %.0f s wall\n",
              db.entries.size(), db.count(0), db.count(1), db.count(2), db.count(3), db.attempted, db.sim_seconds,
              db.wall_seconds);
  for (const auto& [reason, n] : db.skipped) std::printf("  skipped %d: %s\n", n, reason.c_str());
  if (record_only) return 0;
  if (!noise_study.empty()) {
    write_noise_study(model, truth, db, noise_study);
    return 0;
  }
  if (iid_noise_px > 0) {
    std::mt19937_64 rng(seed * 7 + 3);
    std::normal_distribution<double> noise(0.0, iid_noise_px / std::sqrt(2.0));
    for (auto& e : db.entries)
      e.observation.pixel = cal::predict(model, truth, e.observation.end_effector, e.observation.joints) +
                            Eigen::Vector2d(noise(rng), noise(rng));
    std::printf("diagnostic: measurements replaced by the true projection + i.i.d. noise of %.3f px RMS\n", iid_noise_px);
  }

  // Camera-only mode on the rendered photos of the hand boards (what `humanav calibrate-camera
  // <folder> --board 4x3 --square 0.006` does).
  std::optional<cal::CameraCalibrationResult> camera_only;
  if (!record.image_folder.empty()) {
    try {
      camera_only = cal::calibrate_camera_from_images(cal::list_images(record.image_folder), {{4, 3}, 0.006});
      const auto& k = camera_only->intrinsics;
      const auto& t = truth.intrinsics;
      std::printf("camera-only (%zu of %d hand images): fx %+.2f fy %+.2f cx %+.2f cy %+.2f px, kappa %.4f (true %.4f), "
                  "corner RMSE %.3f px\n",
                  camera_only->used_views.size(), record.images, k.fx - t.fx, k.fy - t.fy, k.cx - t.cx, k.cy - t.cy,
                  k.kappa, t.kappa, camera_only->rmse_px);
    } catch (const std::exception& e) {
      std::printf("camera-only mode failed: %s\n", e.what());
    }
  }
  const bench::DetectionErrors detection = bench::detection_errors(model, truth, db);
  std::printf("detector vs the true projection: %.3f px RMS (mean %+.3f, %+.3f px); radial part as kappa %+.5f (true kappa %.4f)\n",
              detection.rms_px, detection.mean_x_px, detection.mean_y_px, detection.kappa_equivalent, truth.intrinsics.kappa);
  std::fflush(stdout);
  const bench::CrossValidationResult r = bench::cross_validate(model, initial, truth, db, cv);
  if (cv.outliers_only) {
    std::printf("outliers of 60 (O_D 60 sets), Huber, validation RMSE per fold:\n");
    for (size_t k = 0; k < r.huber.sizes.size(); ++k) {
      std::printf("  %2d: mean %.3f px, %.2fx of 0 |", r.huber.sizes[k], r.huber.mean(k), r.huber.mean(k) / r.huber.mean(0));
      for (double v : r.huber.samples[k]) std::printf(" %.3f", v);
      std::printf("\n");
    }
    return 0;
  }
  const ErrorSummary e60 = summarise(r.errors, &bench::FoldErrors::od_60);
  const ErrorSummary e25 = summarise(r.errors, &bench::FoldErrors::od_25);
  const ErrorSummary eall = summarise(r.errors, &bench::FoldErrors::all);

  const double all = mean(r.all_rmse);
  const double od25 = curve_mean(r.od, 25), random25 = curve_mean(r.random, 25);
  const double od_vs_all = od25 / all, od_vs_random = od25 / random25;
  const double clean = curve_mean(r.huber, 0), huber10 = curve_mean(r.huber, 10), quad10 = curve_mean(r.quadratic, 10);
  const double solve60 = median(r.solve_60_cpu_s), select25 = median(r.select_25_cpu_s);

  std::printf("\n%d-fold cross-validation, validation RMSE (mean +- sd over folds; random: x%d)\n", r.folds,
              cv.random_repetitions);
  std::printf("  %-5s %-16s %-16s", "N", "O_D", "random");
  for (size_t i = 1; i < r.indices.size() && !quick; ++i) std::printf(" %-16s", r.indices[i].name.substr(0, 5).c_str());
  std::printf("\n");
  for (size_t s = 0; s < r.od.sizes.size(); ++s) {
    std::printf("  %-5d %6.2f +- %-6.2f %6.2f +- %-6.2f", r.od.sizes[s], r.od.mean(s), r.od.stddev(s), r.random.mean(s),
                r.random.stddev(s));
    for (size_t i = 1; i < r.indices.size() && !quick; ++i) std::printf(" %6.2f +- %-6.2f", r.indices[i].mean(s), r.indices[i].stddev(s));
    std::printf("\n");
  }
  std::printf("  all training postures (%d): %.3f px; nominal model %.1f px -> O_D 60 %.3f px\n", r.training_sizes.front(),
              all, r.initial_rmse, r.final_rmse_60);
  if (!quick) {
    std::printf("  arms: all %.3f px, O_D 25 %.3f px, random 25 %.3f px | legs: all %.3f px, O_D 25 %.3f px, random 25 %.3f px\n",
                mean(r.arms_all_rmse), curve_mean(r.arms_od, 25), curve_mean(r.arms_random, 25), mean(r.legs_all_rmse),
                curve_mean(r.legs_od, 25), curve_mean(r.legs_random, 25));
  }
  {
    const int i25 = r.od.index_of(25);
    std::printf("  per fold, O_D 25 / all training:");
    for (size_t f = 0; i25 >= 0 && f < r.od.samples[i25].size() && f < r.all_rmse.size(); ++f)
      std::printf(" %.3f/%.3f", r.od.samples[i25][f], r.all_rmse[f]);
    std::printf("\n");
  }
  if (!r.detector_sigma_px.empty())
    std::printf("  noise model (estimated per fold, median): detector %.3f px, encoder %.4f deg\n", median(r.detector_sigma_px),
                median(r.encoder_sigma_deg));
  std::printf("  error against the true projection: O_D 25 observations %.3f px RMS, all training %.3f px\n",
              mean(r.od_25_truth_rms_px), mean(r.training_truth_rms_px));
  if (cv.noise.enabled)
    std::printf("  noise model's prediction: O_D 25 observations %.3f px RMS, all training %.3f px\n",
                mean(r.od_25_predicted_rms_px), mean(r.training_predicted_rms_px));
  std::printf("  outliers of 60:");
  for (size_t k = 0; k < r.huber.sizes.size(); ++k)
    std::printf(" %d: Huber %.3f / quadratic %.2f;", r.huber.sizes[k], r.huber.mean(k), r.quadratic.mean(k));
  for (size_t k = 0; k < r.huber.sizes.size(); ++k)
    for (size_t f = 0; f < r.huber.samples[k].size(); ++f)
      if (r.huber.samples[k][f] > 3 * clean)
        std::printf("\n  outliers: %d of 60, fold %zu: Huber diverged to %.2f px (a local minimum)", r.huber.sizes[k], f + 1,
                    r.huber.samples[k][f]);
  std::printf("\nparameter errors against the true robot (median over folds):\n");
  print_errors("all training postures", eall);
  print_errors("O_D 25", e25);
  print_errors("O_D 60", e60);
  const double kappa_sd = median_of(r.errors, [](const bench::FoldErrors& e) { return e.od_60_kappa_sd; });
  const double fx_sd = median_of(r.errors, [](const bench::FoldErrors& e) { return e.od_60_fx_sd; });
  std::printf("  O_D 60 standard deviations (Ceres covariance, fold median): kappa %.4f (%.1f %% of the true %.4f), fx %.2f px\n",
              kappa_sd, 100 * kappa_sd / std::abs(truth.intrinsics.kappa), truth.intrinsics.kappa, fx_sd);

  std::printf("\n%-44s %10s %10s %s\n", "target", "measured", "target", "");
  auto row = [](const char* name, double v, double target) {
    std::printf("%-44s %10.3f %10.3f %s\n", name, v, target, v <= target ? "ok" : "MISSED");
    return v <= target;
  };
  row("rmse_25_od_vs_all_ratio", od_vs_all, 1.5);
  row("rmse_25_od_vs_random_ratio", od_vs_random, 0.5);
  row("joint_offset_rms_deg (O_D 60)", e60.rms_deg, 0.2);
  row("intrinsics_max_rel_error (%, O_D 60)", e60.max_pct, 1.0);
  row("huber_10_of_60_vs_clean_ratio", huber10 / clean, 1.1);
  row("solve_60_cpu_s", solve60, 0.2);
  std::printf("%-44s %10.3f %10s (pool of %d training postures; 3000: calibration_measure_selection)\n", "select_25_cpu_s",
              select25, "10 (3000)", r.training_sizes.front());

  // Plots.
  const std::filesystem::path out(json);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  const std::string stem = (out.parent_path() / out.stem()).string();
  bench::LinePlot selection{"O_D-select vs random (thesis Fig. 2.4 top), " + std::to_string(r.folds) + "-fold CV, seed " +
                                std::to_string(seed),
                            "number of postures", "validation RMSE (px)", {series_of(r.od, 0), series_of(r.random, 1)},
                            true, all, "all training"};
  bench::write_line_plot(selection, stem + "_selection.png");
  if (!quick) {
    bench::LinePlot indices{"observability indices (thesis Fig. 2.4 bottom)", "number of postures", "validation RMSE (px)",
                            {}, true, all, "all training"};
    for (size_t i = 0; i < r.indices.size(); ++i) indices.series.push_back(series_of(r.indices[i], static_cast<int>(i)));
    bench::write_line_plot(indices, stem + "_indices.png");
    bench::LinePlot parts{"arms and legs separately (thesis Fig. 2.5)", "number of postures", "validation RMSE (px)",
                          {series_of(r.arms_od, 0), series_of(r.arms_random, 0, true), series_of(r.legs_od, 1),
                           series_of(r.legs_random, 1, true)},
                          true, std::nullopt, ""};
    bench::write_line_plot(parts, stem + "_arms_legs.png");
  }
  bench::LinePlot outliers{"60 O_D postures with k replaced by random pixels (thesis Fig. 2.6)",
                           "corrupted measurements (%)", "validation RMSE (px)",
                           {series_of(r.huber, 2, false, 100.0 / 60), series_of(r.quadratic, 1, false, 100.0 / 60)}, true,
                           std::nullopt, ""};
  bench::write_line_plot(outliers, stem + "_outliers.png");
  std::vector<std::string> chains;
  std::vector<std::vector<Eigen::Vector2d>> before, after;
  for (const auto& c : r.residuals) chains.push_back(c.end_effector), before.push_back(c.before), after.push_back(c.after);
  bench::write_residual_plot(chains, before, after,
                             "validation residuals (px), nominal model (top) and O_D 60 (bottom), all folds (Fig. 2.7)",
                             stem + "_residuals.png");

  std::ofstream j(json);
  j << "{\n  \"seed\": " << seed << ",\n  \"database_postures\": " << db.entries.size() << ",\n  \"attempted_postures\": "
    << db.attempted << ",\n  \"record_wall_s\": " << json_number(db.wall_seconds) << ",\n  \"folds\": " << r.folds
    << ",\n  \"rmse_25_od_vs_all_ratio\": " << json_number(od_vs_all)
    << ",\n  \"rmse_25_od_vs_random_ratio\": " << json_number(od_vs_random)
    << ",\n  \"joint_offset_rms_deg\": " << json_number(e60.rms_deg)
    << ",\n  \"intrinsics_max_rel_error\": " << json_number(e60.max_pct)
    << ",\n  \"intrinsics_max_rel_error_unit\": \"percent, fx fy cx cy (kappa separately below)\""
    << ",\n  \"kappa_rel_error_percent\": " << json_number(e60.kappa_pct)
    << ",\n  \"huber_10_of_60_vs_clean_ratio\": " << json_number(huber10 / clean)
    << ",\n  \"quadratic_10_of_60_vs_clean_ratio\": " << json_number(quad10 / clean)
    << ",\n  \"detection_rms_px\": " << json_number(detection.rms_px)
    << ",\n  \"detection_radial_kappa_equivalent\": " << json_number(detection.kappa_equivalent)
    << ",\n  \"true_kappa\": " << json_number(truth.intrinsics.kappa)
    << ",\n  \"kappa_sd_od_60\": " << json_number(kappa_sd) << ",\n  \"fx_sd_px_od_60\": " << json_number(fx_sd)
    << ",\n  \"camera_only\": " << camera_only_json(camera_only, truth.intrinsics)
    << ",\n  \"solve_60_cpu_s\": " << json_number(solve60) << ",\n  \"select_25_cpu_s\": " << json_number(select25)
    << ",\n  \"select_pool_size\": " << r.training_sizes.front()
    << ",\n  \"rmse_all_training_px\": " << json_number(all) << ",\n  \"rmse_25_od_px\": " << json_number(od25)
    << ",\n  \"rmse_25_random_px\": " << json_number(random25) << ",\n  \"rmse_initial_px\": " << json_number(r.initial_rmse)
    << ",\n  \"rmse_60_od_px\": " << json_number(r.final_rmse_60)
    << ",\n  \"noise_model\": {\"weighted\": " << (cv.noise.enabled ? "true" : "false") << ", \"estimated\": "
    << (cv.noise.enabled && cv.estimate_noise ? "true" : "false")
    << ", \"detector_sigma_px\": " << json_number(r.detector_sigma_px.empty() ? cv.noise.detector_sigma_px : median(r.detector_sigma_px))
    << ", \"encoder_sigma_deg\": "
    << json_number(r.encoder_sigma_deg.empty() ? cv.noise.encoder_sigma_rad * 180 / M_PI : median(r.encoder_sigma_deg)) << "}"
    << ",\n  \"truth_error_25_od_px\": " << json_number(mean(r.od_25_truth_rms_px))
    << ",\n  \"truth_error_training_px\": " << json_number(mean(r.training_truth_rms_px)) << ",\n  \"curves\": {\"od\": " << json_curve(r.od)
    << ", \"random\": " << json_curve(r.random);
  for (size_t i = 1; i < r.indices.size() && !quick; ++i) j << ", \"" << r.indices[i].name << "\": " << json_curve(r.indices[i]);
  if (!quick)
    j << ", \"arms_od\": " << json_curve(r.arms_od) << ", \"arms_random\": " << json_curve(r.arms_random)
      << ", \"legs_od\": " << json_curve(r.legs_od) << ", \"legs_random\": " << json_curve(r.legs_random)
      << ", \"arms_all_px\": " << json_number(mean(r.arms_all_rmse)) << ", \"legs_all_px\": " << json_number(mean(r.legs_all_rmse));
  j << ", \"outliers_huber\": " << json_curve(r.huber) << ", \"outliers_quadratic\": " << json_curve(r.quadratic)
    << "},\n  \"parameter_errors\": {\"od_60\": " << json_errors(e60) << ",\n    \"od_25\": " << json_errors(e25)
    << ",\n    \"all_training\": " << json_errors(eall) << "}\n}\n";
  std::printf("wrote %s and %s_*.png\n", json.c_str(), stem.c_str());
  return 0;
}

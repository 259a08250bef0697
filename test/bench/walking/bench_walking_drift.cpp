// ./humanav bench walking_drift: FK-odometry drift of the simulated Nao over seeded straight walks,
// against thesis 5.5.2 (15.3 cm and 1.76 deg per metre). Prints a table, writes a JSON summary
// and a plot of the true and the odometry trajectories.

#include "drift_experiment.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>

namespace {

using humanav::bench::DriftOptions;
using humanav::bench::DriftSummary;
using humanav::bench::kThesisDriftCmPerM;
using humanav::bench::kThesisDriftDegPerM;

/// The acceptance criterion of the issue: both mean drifts within +-30 % of the thesis.
bool within_thirty_percent(const DriftSummary& s) {
  return std::abs(s.ratio_cm() - 1) <= 0.3 && std::abs(s.ratio_deg() - 1) <= 0.3;
}

void print_table(const DriftSummary& s) {
  std::printf("%6s %10s %10s %10s %10s %10s\n", "seed", "walked m", "xy err m", "yaw err deg", "cm/m", "deg/m");
  for (const auto& r : s.runs)
    std::printf("%6llu %10.3f %10.3f %10.2f %10.2f %10.2f\n", static_cast<unsigned long long>(r.seed), r.distance,
                r.xy_error, r.yaw_error * 180 / M_PI, r.cm_per_m(), r.deg_per_m());
  std::printf("%6s %10s %10s %10s %10.2f %10.2f\n", "mean", "", "", "", s.mean_cm_per_m, s.mean_deg_per_m);
  std::printf("%6s %10s %10s %10s %10.2f %10.2f\n", "thesis", "", "", "", kThesisDriftCmPerM, kThesisDriftDegPerM);
  std::printf("%6s %10s %10s %10s %10.2f %10.2f   (pass: within 0.70 .. 1.30)\n", "ratio", "", "", "", s.ratio_cm(),
              s.ratio_deg());
}

void write_json(const DriftSummary& s, const DriftOptions& o, double seconds, const std::string& path) {
  std::ofstream out(path);
  out << std::setprecision(6) << "{\n"
      << "  \"benchmark\": \"walking_drift\",\n"
      << "  \"runs\": " << s.runs.size() << ",\n"
      << "  \"distance_m\": " << o.distance << ",\n"
      << "  \"velocity_mps\": " << o.vx << ",\n"
      << "  \"odometry_drift_cm_per_m\": " << s.mean_cm_per_m << ",\n"
      << "  \"odometry_drift_deg_per_m\": " << s.mean_deg_per_m << ",\n"
      << "  \"thesis_drift_cm_per_m\": " << kThesisDriftCmPerM << ",\n"
      << "  \"thesis_drift_deg_per_m\": " << kThesisDriftDegPerM << ",\n"
      << "  \"ratio_cm_per_m\": " << s.ratio_cm() << ",\n"
      << "  \"ratio_deg_per_m\": " << s.ratio_deg() << ",\n"
      << "  \"within_30_percent\": " << (within_thirty_percent(s) ? "true" : "false") << ",\n"
      << "  \"wall_time_s\": " << seconds << ",\n"
      << "  \"per_seed\": [\n";
  for (size_t i = 0; i < s.runs.size(); ++i) {
    const auto& r = s.runs[i];
    out << "    {\"seed\": " << r.seed << ", \"walked_m\": " << r.distance << ", \"xy_error_m\": " << r.xy_error
        << ", \"yaw_error_deg\": " << r.yaw_error * 180 / M_PI << ", \"cm_per_m\": " << r.cm_per_m()
        << ", \"deg_per_m\": " << r.deg_per_m() << "}" << (i + 1 < s.runs.size() ? "," : "") << "\n";
  }
  out << "  ]\n}\n";
}

/// True (solid) and odometry (thin) torso paths of every run, in a common metric frame.
void write_plot(const DriftSummary& s, const std::string& path) {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  for (const auto& r : s.runs)
    for (const auto* line : {&r.truth, &r.odometry})
      for (const auto& p : *line) {
        x_min = std::min(x_min, p.x), x_max = std::max(x_max, p.x);
        y_min = std::min(y_min, p.y), y_max = std::max(y_max, p.y);
      }
  const double margin = 0.2, scale = 300;   // px per metre
  x_min -= margin, y_min -= margin, x_max += margin, y_max += margin;
  const int width = static_cast<int>((x_max - x_min) * scale), height = static_cast<int>((y_max - y_min) * scale) + 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  auto pixel = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - x_min) * scale), static_cast<int>((y_max - y) * scale));
  };
  for (double gx = std::ceil(x_min * 2) / 2; gx <= x_max; gx += 0.5)
    cv::line(image, pixel(gx, y_min), pixel(gx, y_max), cv::Scalar(225, 225, 225), 1);
  for (double gy = std::ceil(y_min * 2) / 2; gy <= y_max; gy += 0.5)
    cv::line(image, pixel(x_min, gy), pixel(x_max, gy), cv::Scalar(225, 225, 225), 1);
  for (size_t i = 0; i < s.runs.size(); ++i) {
    cv::Mat hue(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(170.0 * i / s.runs.size()), 220, 200));
    cv::cvtColor(hue, hue, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = hue.at<cv::Vec3b>(0, 0);
    const cv::Scalar colour(c[0], c[1], c[2]);
    const auto& r = s.runs[i];
    auto segment = [&](const humanav::geometry::Pose2& a, const humanav::geometry::Pose2& b, int thickness) {
      cv::line(image, pixel(a.x, a.y), pixel(b.x, b.y), colour, thickness, cv::LINE_AA);
    };
    for (size_t k = 1; k < r.truth.size(); ++k) segment(r.truth[k - 1], r.truth[k], 2);
    for (size_t k = 1; k < r.odometry.size(); k += 2) segment(r.odometry[k - 1], r.odometry[k], 1);   // dashed
    cv::circle(image, pixel(r.truth.back().x, r.truth.back().y), 4, colour, cv::FILLED);
    cv::circle(image, pixel(r.odometry.back().x, r.odometry.back().y), 4, colour, 1);
  }
  char caption[200];
  std::snprintf(caption, sizeof caption,
                "solid: ground truth, dashed: FK odometry; grid 0.5 m; drift %.1f cm/m, %.2f deg/m (thesis 15.3, 1.76)",
                s.mean_cm_per_m, s.mean_deg_per_m);
  cv::putText(image, caption, cv::Point(10, height - 20), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::imwrite(path, image);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"FK-odometry drift of the simulated Nao against thesis 5.5.2"};
  int runs = 20;
  uint64_t first_seed = 1;
  DriftOptions options;
  std::string output = "bench-results/walking_drift.json";
  app.add_option("--runs", runs, "number of seeded walks");
  app.add_option("--first-seed", first_seed, "seed of the first walk (then +1 per walk)");
  app.add_option("--distance", options.distance, "odometry distance of each walk (m)");
  app.add_option("--vx", options.vx, "forward velocity command (m/s)");
  app.add_option("--vtheta", options.vtheta, "turn rate command (rad/s)");
  app.add_flag("!--no-imu", options.use_imu, "odometry without the IMU roll/pitch correction");
  app.add_option("--output", output, "JSON summary; the plot is written beside it (.png)");
  CLI11_PARSE(app, argc, argv);

  const auto start = std::chrono::steady_clock::now();
  const DriftSummary summary = humanav::bench::run_drift_statistics(runs, first_seed, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  print_table(summary);
  const std::filesystem::path directory = std::filesystem::path(output).parent_path();
  if (!directory.empty()) std::filesystem::create_directories(directory);
  write_json(summary, options, seconds, output);
  const std::string plot = std::filesystem::path(output).replace_extension(".png").string();
  write_plot(summary, plot);
  std::printf("wrote %s and %s (%.1f s)\n", output.c_str(), plot.c_str(), seconds);
  return within_thirty_percent(summary) ? 0 : 1;
}

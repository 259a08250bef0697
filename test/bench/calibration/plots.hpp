#pragma once
// PNG plots of the calibration benchmark, drawn with OpenCV (no plotting dependency).

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace humanav::calibration::bench {

struct Series {
  std::string label;
  std::vector<double> x, mean, stddev;   // stddev empty: no error bars
  int colour = 0;                        // index into the palette
  bool dashed = false;
};

struct LinePlot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  bool log_y = true;
  std::optional<double> reference;       // a horizontal line, e.g. the all-postures RMSE
  std::string reference_label;
};

void write_line_plot(const LinePlot& plot, const std::string& path);

/// Fig. 2.7: residuals (px) in x and y per chain, before (top row) and after (bottom row).
void write_residual_plot(const std::vector<std::string>& chains, const std::vector<std::vector<Eigen::Vector2d>>& before,
                         const std::vector<std::vector<Eigen::Vector2d>>& after, const std::string& title,
                         const std::string& path);

}  // namespace humanav::calibration::bench

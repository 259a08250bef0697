#include "plots.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace humanav::calibration::bench {
namespace {

const cv::Scalar kPalette[] = {{180, 90, 20}, {40, 40, 210}, {40, 150, 40}, {0, 140, 230}, {150, 60, 150}, {90, 90, 90}};
const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225);

void text(cv::Mat& image, const std::string& s, cv::Point at, double scale = 0.45, cv::Scalar colour = kBlack) {
  cv::putText(image, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, 1, cv::LINE_AA);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : (std::abs(v) >= 1 ? "%.1f" : "%.2g"), v);
  return buf;
}

void dashed_line(cv::Mat& image, cv::Point a, cv::Point b, cv::Scalar colour, int thickness) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  for (double s = 0; s < length; s += 12) {
    const double e = std::min(s + 7, length);
    cv::line(image, a + (b - a) * (s / length), a + (b - a) * (e / length), colour, thickness, cv::LINE_AA);
  }
}

}  // namespace

void write_line_plot(const LinePlot& plot, const std::string& path) {
  const int width = 900, height = 560, left = 95, right = 220, top = 40, bottom = 60;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double x_min = INFINITY, x_max = -INFINITY, y_min = INFINITY, y_max = -INFINITY;
  for (const auto& s : plot.series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.mean[i])) continue;
      const double sd = s.stddev.empty() ? 0 : s.stddev[i];
      x_min = std::min(x_min, s.x[i]), x_max = std::max(x_max, s.x[i]);
      y_min = std::min(y_min, plot.log_y ? s.mean[i] : s.mean[i] - sd), y_max = std::max(y_max, s.mean[i] + sd);
    }
  if (plot.reference) y_min = std::min(y_min, *plot.reference), y_max = std::max(y_max, *plot.reference);
  if (!std::isfinite(x_min)) x_min = 0, x_max = 1, y_min = 0.1, y_max = 1;
  if (x_max == x_min) x_max = x_min + 1;
  auto fy = [&](double y) { return plot.log_y ? std::log10(std::max(y, 1e-3)) : y; };
  double lo = plot.log_y ? std::floor(fy(y_min)) : std::min(0.0, y_min), hi = plot.log_y ? std::ceil(fy(y_max)) : y_max * 1.1;
  if (hi <= lo) hi = lo + 1;
  const int pw = width - left - right, ph = height - top - bottom;
  auto px = [&](double x, double y) {
    return cv::Point(left + static_cast<int>((x - x_min) / (x_max - x_min) * pw),
                     top + static_cast<int>((hi - fy(y)) / (hi - lo) * ph));
  };
  // Grid and ticks.
  if (plot.log_y) {
    for (double d = lo; d <= hi; d += 1)
      for (int m = 1; m < 10; ++m) {
        const double y = std::pow(10.0, d) * m;
        if (fy(y) > hi) break;
        cv::line(image, px(x_min, y), px(x_max, y), m == 1 ? cv::Scalar(200, 200, 200) : kGrid, 1);
        if (m == 1 || m == 2 || m == 5) text(image, number(y), px(x_min, y) + cv::Point(-55, 5), 0.4);
      }
  } else {
    for (int k = 0; k <= 5; ++k) {
      const double y = lo + (hi - lo) * k / 5;
      cv::line(image, px(x_min, y), px(x_max, y), kGrid, 1);
      text(image, number(y), px(x_min, y) + cv::Point(-55, 5), 0.4);
    }
  }
  std::vector<double> xs;
  for (const auto& s : plot.series) xs.insert(xs.end(), s.x.begin(), s.x.end());
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  for (double x : xs) {
    cv::line(image, px(x, std::pow(10.0, hi)), px(x, plot.log_y ? std::pow(10.0, lo) : lo), kGrid, 1);
    text(image, number(x), cv::Point(px(x, 1).x - 8, top + ph + 18), 0.4);
  }
  cv::rectangle(image, cv::Point(left, top), cv::Point(left + pw, top + ph), kBlack, 1);
  if (plot.reference) {
    dashed_line(image, px(x_min, *plot.reference), px(x_max, *plot.reference), kBlack, 1);
    text(image, plot.reference_label, px(x_max, *plot.reference) + cv::Point(8, 4), 0.4);
  }
  // Series with error bars, legend.
  for (size_t k = 0; k < plot.series.size(); ++k) {
    const auto& s = plot.series[k];
    const cv::Scalar colour = kPalette[s.colour % 6];
    const cv::Point shift(static_cast<int>(k) * 3 - static_cast<int>(plot.series.size()), 0);   // bars side by side
    std::optional<cv::Point> previous;
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.mean[i])) continue;
      const cv::Point p = px(s.x[i], s.mean[i]) + shift;
      if (!s.stddev.empty() && s.stddev[i] > 0) {
        const cv::Point a = px(s.x[i], s.mean[i] + s.stddev[i]) + shift;
        const cv::Point b = px(s.x[i], plot.log_y ? std::max(s.mean[i] - s.stddev[i], std::pow(10.0, lo)) : s.mean[i] - s.stddev[i]) + shift;
        cv::line(image, a, b, colour, 1);
        cv::line(image, a - cv::Point(3, 0), a + cv::Point(3, 0), colour, 1);
        cv::line(image, b - cv::Point(3, 0), b + cv::Point(3, 0), colour, 1);
      }
      if (previous) s.dashed ? dashed_line(image, *previous, p, colour, 2) : cv::line(image, *previous, p, colour, 2, cv::LINE_AA);
      cv::circle(image, p, 3, colour, cv::FILLED, cv::LINE_AA);
      previous = p;
    }
    const cv::Point at(left + pw + 15, top + 20 + 22 * static_cast<int>(k));
    s.dashed ? dashed_line(image, at, at + cv::Point(25, 0), colour, 2) : cv::line(image, at, at + cv::Point(25, 0), colour, 2);
    text(image, s.label, at + cv::Point(32, 5), 0.42);
  }
  text(image, plot.title, cv::Point(left, 25), 0.55);
  text(image, plot.x_label, cv::Point(left + pw / 2 - 80, height - 15), 0.45);
  cv::Mat label(28, ph, CV_8UC3, cv::Scalar(255, 255, 255));
  text(label, plot.y_label + (plot.log_y ? " (log)" : ""), cv::Point(10, 20), 0.45);
  cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
  label.copyTo(image(cv::Rect(4, top, 28, ph)));
  cv::imwrite(path, image);
}

void write_residual_plot(const std::vector<std::string>& chains, const std::vector<std::vector<Eigen::Vector2d>>& before,
                         const std::vector<std::vector<Eigen::Vector2d>>& after, const std::string& title,
                         const std::string& path) {
  const int panel = 260, gap = 20, top = 50, cols = static_cast<int>(chains.size());
  cv::Mat image(top + 2 * (panel + gap + 20), gap + cols * (panel + gap), CV_8UC3, cv::Scalar(255, 255, 255));
  for (int row = 0; row < 2; ++row) {
    const auto& data = row == 0 ? before : after;
    double range = 1.0;   // symmetric axis: the 98th percentile of |e| over the row
    std::vector<double> magnitudes;
    for (const auto& chain : data)
      for (const auto& e : chain) magnitudes.push_back(e.cwiseAbs().maxCoeff());
    if (!magnitudes.empty()) {
      std::sort(magnitudes.begin(), magnitudes.end());
      range = std::max(0.5, 1.1 * magnitudes[static_cast<size_t>(0.98 * (magnitudes.size() - 1))]);
    }
    for (int c = 0; c < cols; ++c) {
      const cv::Point origin(gap + c * (panel + gap), top + row * (panel + gap + 20));
      cv::rectangle(image, origin, origin + cv::Point(panel, panel), kBlack, 1);
      const cv::Point centre = origin + cv::Point(panel / 2, panel / 2);
      cv::line(image, cv::Point(origin.x, centre.y), cv::Point(origin.x + panel, centre.y), kGrid, 1);
      cv::line(image, cv::Point(centre.x, origin.y), cv::Point(centre.x, origin.y + panel), kGrid, 1);
      double sum = 0;
      for (const auto& e : data[c]) {
        sum += e.squaredNorm();
        const cv::Point p = centre + cv::Point(static_cast<int>(e.x() / range * panel / 2), static_cast<int>(e.y() / range * panel / 2));
        if (p.inside(cv::Rect(origin, cv::Size(panel, panel)))) cv::circle(image, p, 2, kPalette[c % 6], cv::FILLED);
      }
      char caption[120];
      std::snprintf(caption, sizeof caption, "%s %s: RMSE %.2f px", chains[c].c_str(), row == 0 ? "before" : "after",
                    data[c].empty() ? 0.0 : std::sqrt(sum / data[c].size()));
      text(image, caption, origin + cv::Point(4, panel + 15), 0.42);
      text(image, "+-" + number(range) + " px", origin + cv::Point(4, 14), 0.38);
    }
  }
  text(image, title, cv::Point(gap, 25), 0.55);
  cv::imwrite(path, image);
}

}  // namespace humanav::calibration::bench

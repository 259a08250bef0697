#include <humanav/depth_odometry/height_edges.hpp>
#include <humanav/process/cpu_time.hpp>

#include <Eigen/Eigenvalues>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace humanav::depth_odometry {

namespace {

using process::thread_cpu_seconds;

/// The image of the highest point per cell around `origin` (NaN: no point). One-cell holes (the
/// far views' sampling) take the mean of their known neighbours. A gap of up to max_gap cells
/// between two known cells of a row or column, the lower one beyond it, is the shadow a drop
/// casts (the lower tread behind a step's edge is out of sight): it takes the lower height, so
/// that the edge is where the upper surface ends.
cv::Mat1f height_image(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Eigen::Vector2d& origin, int size, double resolution,
                       int max_gap) {
  cv::Mat1f image(size, size, std::numeric_limits<float>::quiet_NaN());
  for (const auto& p : cloud) {
    const int u = static_cast<int>(std::floor((p.x - origin.x()) / resolution));
    const int v = static_cast<int>(std::floor((p.y - origin.y()) / resolution));
    if (u < 0 || v < 0 || u >= size || v >= size || !std::isfinite(p.z)) continue;
    float& h = image(v, u);
    if (std::isnan(h) || p.z > h) h = p.z;
  }
  cv::Mat1f filled = image.clone();
  for (int v = 1; v + 1 < size; ++v)
    for (int u = 1; u + 1 < size; ++u) {
      if (!std::isnan(image(v, u))) continue;
      double sum = 0;
      int known = 0;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du)
          if (const float h = image(v + dv, u + du); !std::isnan(h)) sum += h, ++known;
      if (known >= 4) filled(v, u) = static_cast<float>(sum / known);
    }
  // shadows: along rows, then along columns (transposed)
  for (int pass = 0; pass < 2; ++pass) {
    cv::Mat1f work = pass == 0 ? filled : cv::Mat1f(filled.t());
    for (int r = 0; r < work.rows; ++r) {
      int last = -1;
      for (int c = 0; c < work.cols; ++c) {
        if (std::isnan(work(r, c))) continue;
        if (last >= 0 && c - last > 1 && c - last - 1 <= max_gap) {
          const float low = std::min(work(r, last), work(r, c));
          for (int k = last + 1; k < c; ++k) work(r, k) = low;
        }
        last = c;
      }
    }
    filled = pass == 0 ? work : cv::Mat1f(work.t());
  }
  return filled;
}

cv::Mat1b known_cells(const cv::Mat1f& image) {
  cv::Mat1b known;
  cv::compare(image, image, known, cv::CMP_EQ);   // NaN is unequal to itself
  return known;
}

cv::Mat1f without_unknown(const cv::Mat1f& image, float fill) {
  cv::Mat1f out = image.clone();   // (a region of an image: clone() makes it continuous)
  cv::patchNaNs(out, fill);
  return out;
}

}  // namespace

std::string validate(const HeightEdgeOptions& o) {
  if (!(o.resolution > 0.001 && o.resolution < 0.1)) return "height_edges.resolution must be in (0.001, 0.1) m";
  if (!(o.radius > 10 * o.resolution && o.radius / o.resolution < 2000)) return "height_edges.radius must span 10 .. 2000 cells";
  if (!(o.min_slope > 0)) return "height_edges.min_slope must be positive";
  if (o.min_edge_cells < 3 || o.max_iterations < 1) return "height_edges: min_edge_cells >= 3 and max_iterations >= 1";
  if (!(o.min_correlation > 0 && o.min_correlation < 1)) return "height_edges.min_correlation must be in (0, 1)";
  if (!(o.max_translation > 0) || !(o.max_rotation > 0)) return "height_edges: max_translation and max_rotation must be positive";
  if (!(o.min_information > 0 && o.min_information < 1)) return "height_edges.min_information must be in (0, 1)";
  return {};
}

HeightEdgeFit fit_height_edges(const pcl::PointCloud<pcl::PointXYZ>& target, const pcl::PointCloud<pcl::PointXYZ>& source,
                               const Eigen::Vector2d& centre, const HeightEdgeOptions& o) {
  HeightEdgeFit fit;
  const double t0 = thread_cpu_seconds();
  const auto done = [&](const std::string& why) {
    fit.failure = why;
    fit.ok = why.empty();
    fit.seconds = thread_cpu_seconds() - t0;
    return fit;
  };
  const int size = static_cast<int>(std::ceil(2 * o.radius / o.resolution));
  const Eigen::Vector2d origin = centre - Eigen::Vector2d::Constant(o.radius);
  const int gap = static_cast<int>(std::lround(o.max_shadow / o.resolution));
  const cv::Mat1f t = height_image(target, origin, size, o.resolution, gap), s = height_image(source, origin, size, o.resolution, gap);
  // Both known, and far enough from an unknown cell that ECC's smoothing and gradients do not
  // take the border of what was seen for an edge.
  cv::Mat1b mask;
  cv::bitwise_and(known_cells(t), known_cells(s), mask);
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
  if (cv::countNonZero(mask) == 0) return done("the height images do not overlap");
  // Only the overlap and a margin for the motion are worked on (the views cover a wedge).
  const int margin = static_cast<int>(std::ceil(o.max_translation / o.resolution)) + 4;
  const cv::Rect roi = (cv::boundingRect(mask) + cv::Size(2 * margin, 2 * margin) - cv::Point(margin, margin)) & cv::Rect(0, 0, size, size);
  const Eigen::Vector2d corner = origin + o.resolution * Eigen::Vector2d(roi.x, roi.y);   // of the region's cell (0, 0)
  mask = mask(roi).clone();
  // Unknown cells at the mean height of the overlap (outside the mask ECC reads them only through
  // its smoothing at the mask's border).
  const float fill = static_cast<float>(cv::mean(t(roi), mask)[0]);
  const cv::Mat1f template_image = without_unknown(t(roi), fill), input_image = without_unknown(s(roi), fill);

  // Edge cells of the target and the information they give (x, y, yaw about the centre).
  cv::Mat1f smooth, gx, gy;
  cv::GaussianBlur(template_image, smooth, {5, 5}, 0);
  cv::Sobel(smooth, gx, CV_32F, 1, 0, 3, 1.0 / (8 * o.resolution));
  cv::Sobel(smooth, gy, CV_32F, 0, 1, 3, 1.0 / (8 * o.resolution));
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask(v, u) || std::hypot(gx(v, u), gy(v, u)) < o.min_slope) continue;
      const Eigen::Vector2d p = corner + o.resolution * Eigen::Vector2d(u + 0.5, v + 0.5) - centre;
      const Eigen::Vector3d j(gx(v, u), gy(v, u), -gx(v, u) * p.y() + gy(v, u) * p.x());
      fit.information += j * j.transpose();
      ++fit.edge_cells;
    }
  if (fit.edge_cells < o.min_edge_cells)
    return done("too few height edges (" + std::to_string(fit.edge_cells) + " cells, need " + std::to_string(o.min_edge_cells) + ")");

  // ECC: warp W with input(W(x)) ~ template(x), pixel coordinates (x along world x, y along world y).
  cv::Mat warp = cv::Mat::eye(2, 3, CV_32F);
  try {
    fit.correlation = cv::findTransformECC(template_image, input_image, warp, cv::MOTION_EUCLIDEAN,
                                           cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, o.max_iterations, 1e-6),
                                           mask, 5);
  } catch (const cv::Exception& e) {
    return done(std::string("ECC did not converge: ") + e.what());
  }
  if (!(fit.correlation >= o.min_correlation))
    return done("height images correlate " + std::to_string(fit.correlation) + " (need " + std::to_string(o.min_correlation) + ")");
  // The correction moves the source back: delta(w) = W^-1 in world coordinates, about the centre.
  const double theta = std::atan2(warp.at<float>(1, 0), warp.at<float>(0, 0));
  const Eigen::Rotation2Dd back(-theta);
  const Eigen::Vector2d shift(o.resolution * warp.at<float>(0, 2), o.resolution * warp.at<float>(1, 2));
  const Eigen::Vector2d pivot = corner + Eigen::Vector2d::Constant(0.5 * o.resolution);   // pixel (0, 0)
  const Eigen::Vector2d tau = (pivot - centre) - back * (pivot - centre) - back * shift;
  fit.delta = Eigen::Vector3d(tau.x(), tau.y(), -theta);
  return done({});
}

bool fixed_nothing(const Eigen::Matrix3d& constrained, const HeightEdgeOptions& o) {
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(constrained).eigenvalues().maxCoeff() < o.min_alignment_information;
}

Eigen::Vector3d free_part(const HeightEdgeFit& fit, const Eigen::Matrix3d& constrained, const HeightEdgeOptions& o) {
  if (!fit.ok) return Eigen::Vector3d::Zero();
  // Only where the alignment fixed no planar direction at all (treads alone, or a fallback to
  // odometry): beside a direction GICP fixed, the edges' estimate of the free ones (along a bar,
  // say) is no better than odometry's - `Fixture.ABarAloneLeavesSlidingAlongItToOdometry`.
  if (!fixed_nothing(constrained, o)) return Eigen::Vector3d::Zero();
  // The directions the edges fix (their information along them at least min_information of its
  // largest): the fit's motion along those.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> edges(fit.information);
  const double edge_largest = edges.eigenvalues().maxCoeff();
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (!(edges.eigenvalues()(i) >= o.min_information * edge_largest)) continue;
    const Eigen::Vector3d direction = edges.eigenvectors().col(i);
    out += direction * direction.dot(fit.delta);
  }
  return out;
}

geometry::Pose3 planar_increment(const Eigen::Vector3d& delta, const Eigen::Vector2d& centre) {
  geometry::Pose3 p = geometry::Pose3::Identity();
  p.linear() = Eigen::AngleAxisd(delta.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d c(centre.x(), centre.y(), 0);
  p.translation() = c - p.linear() * c + Eigen::Vector3d(delta.x(), delta.y(), 0);
  return p;
}

}  // namespace humanav::depth_odometry

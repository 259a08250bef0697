// Checkerboard marker detection on synthetic images.

#include "checkerboard_images.hpp"

#include <humanav/calibration/marker_detector.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanav::calibration;
using namespace humanav::calibration::test;

namespace {

const BoardSize kMarker{4, 3};

cv::Mat background(int grey = 110) { return cv::Mat(480, 640, CV_8UC1, cv::Scalar(grey)); }

cv::Mat to_rgb(const cv::Mat& grey) {
  cv::Mat rgb;
  cv::cvtColor(grey, rgb, cv::COLOR_GRAY2RGB);
  return rgb;
}

}  // namespace

TEST(MarkerDetector, FindsTheProjectiveCentreToATenthOfAPixel) {
  const BoardTexture board(kMarker, 20.0);
  struct View {
    cv::Point2d centre;
    double scale, angle, tilt_x, tilt_y;
  };
  for (const View& v : {View{{320, 240}, 1.0, 0.0, 0.0, 0.0}, View{{150.3, 380.7}, 0.7, 0.5, 0.0008, -0.0005},
                        View{{500.5, 120.2}, 1.3, -0.9, -0.0006, 0.0009}, View{{260, 300}, 0.55, 2.5, 0.001, 0.001}}) {
    const cv::Matx33d H = board_homography(board, kMarker, v.centre, v.scale, v.angle, v.tilt_x, v.tilt_y);
    cv::Mat image = background();
    draw_warped(image, board, H);
    const DetectionResult d = detect_marker(to_rgb(image));
    ASSERT_TRUE(d) << d.rejection;
    const cv::Point2d truth = apply_homography(H, board.pixel(1.5, 1.0));
    EXPECT_NEAR(d.board->centre.x(), truth.x, 0.1);
    EXPECT_NEAR(d.board->centre.y(), truth.y, 0.1);
    EXPECT_EQ(d.board->corners.size(), 12u);
    EXPECT_GT(d.board->contrast, 150.0);
    EXPECT_LT(d.board->grid_error_px, 0.2);
  }
}

TEST(MarkerDetector, AcceptsMonoImages) {
  const BoardTexture board(kMarker, 20.0);
  cv::Mat image = background();
  draw_warped(image, board, board_homography(board, kMarker, {320, 240}, 1.0, 0.2, 0, 0));
  EXPECT_TRUE(detect_marker(image));
  EXPECT_FALSE(detect_marker(cv::Mat(480, 640, CV_16UC1, cv::Scalar(0))));
}

TEST(MarkerDetector, ReportsNoBoard) {
  cv::Mat image = background();
  cv::randu(image, cv::Scalar(0), cv::Scalar(255));
  cv::GaussianBlur(image, image, cv::Size(9, 9), 3.0);
  const DetectionResult d = detect_marker(to_rgb(image));
  EXPECT_FALSE(d);
  EXPECT_EQ(d.rejection, "no checkerboard found");
}

TEST(MarkerDetector, RejectsTwoBoardsAsAmbiguous) {
  const BoardTexture board(kMarker, 20.0);
  cv::Mat image = background();
  draw_warped(image, board, board_homography(board, kMarker, {180, 240}, 1.0, 0.1, 0, 0));
  draw_warped(image, board, board_homography(board, kMarker, {470, 250}, 1.0, -0.2, 0, 0));
  const DetectionResult d = detect_marker(to_rgb(image));
  EXPECT_FALSE(d);
  EXPECT_NE(d.rejection.find("second checkerboard"), std::string::npos) << d.rejection;
}

TEST(MarkerDetector, RejectsLowContrast) {
  const BoardTexture faint(kMarker, 20.0, 105, 135);   // 30 grey levels between the squares
  cv::Mat image = background(120);
  draw_warped(image, faint, board_homography(faint, kMarker, {320, 240}, 1.0, 0.3, 0, 0));
  const DetectionResult d = detect_marker(to_rgb(image));
  EXPECT_FALSE(d);
  EXPECT_TRUE(d.rejection.find("low contrast") != std::string::npos || d.rejection == "no checkerboard found")
      << d.rejection;
  DetectorOptions lenient;
  lenient.min_contrast = 10;
  const DetectionResult accepted = detect_marker(to_rgb(image), lenient);
  if (d.rejection.find("low contrast") != std::string::npos) {
    EXPECT_TRUE(accepted) << accepted.rejection;
  }
}

TEST(MarkerDetector, RejectsCornersOffTheGrid) {
  // A board bent along its middle column (its right half curls up): OpenCV still finds the
  // corners, but they do not lie on the image of one plane.
  const BoardTexture board(kMarker, 40.0);
  cv::Mat flat = background();
  draw_warped(flat, board, board_homography(board, kMarker, {320, 240}, 1.0, 0.1, 0, 0));
  cv::Mat map_x(flat.size(), CV_32FC1), map_y(flat.size(), CV_32FC1);
  for (int v = 0; v < flat.rows; ++v)
    for (int u = 0; u < flat.cols; ++u) {
      const double right = std::max(0.0, u - 320.0);
      map_x.at<float>(v, u) = static_cast<float>(u);
      map_y.at<float>(v, u) = static_cast<float>(v + 2.5e-3 * right * right);
    }
  cv::Mat bent;
  cv::remap(flat, bent, map_x, map_y, cv::INTER_LINEAR);
  ASSERT_TRUE(detect_marker(to_rgb(flat)));
  const DetectionResult d = detect_marker(to_rgb(bent));
  EXPECT_FALSE(d) << "grid error " << d.board->grid_error_px;
  EXPECT_NE(d.rejection.find("consistent grid"), std::string::npos) << d.rejection;
}

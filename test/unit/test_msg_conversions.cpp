#include <humanav/msg/cloud.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/opencv.hpp>

#include <gtest/gtest.h>

namespace msg = humanav::msg;
using humanav::geometry::pose_from_xyz_rpy;

TEST(MsgConversions, PoseRoundTrip) {
  auto p = pose_from_xyz_rpy(1, -2, 0.3, 0.1, 0.2, -2.5);
  auto m = msg::to_pose_msg(p);
  EXPECT_TRUE(msg::is_valid(m));
  EXPECT_LT((msg::to_pose3(m).matrix() - p.matrix()).norm(), 1e-12);
  m.orientation.w = std::nan("");
  EXPECT_FALSE(msg::is_valid(m));
}

TEST(MsgConversions, ImageRoundTripAndValidation) {
  cv::Mat rgb(4, 5, CV_8UC3, cv::Scalar(10, 20, 30));
  rgb.at<cv::Vec3b>(2, 3) = {1, 2, 3};
  msg::Owned<humanav_msg_Image> img;
  msg::to_image_msg(rgb, *img);
  EXPECT_EQ(msg::view(img->encoding), "rgb8");
  EXPECT_EQ(msg::validate_image(*img), "");
  cv::Mat back = msg::view_image(*img);
  EXPECT_EQ(back.at<cv::Vec3b>(2, 3), cv::Vec3b(1, 2, 3));
  img->step = 2;
  EXPECT_NE(msg::validate_image(*img).find("step"), std::string::npos);
  EXPECT_THROW(msg::view_image(*img), std::invalid_argument);
  msg::assign(img->encoding, "yuv422");
  EXPECT_NE(msg::validate_image(*img).find("unknown encoding"), std::string::npos);
}

TEST(MsgConversions, CloudFromOrganizedMat) {
  cv::Mat xyz(2, 3, CV_32FC3, cv::Scalar(1, 2, 3));
  xyz.at<cv::Vec3f>(1, 1) = {NAN, NAN, NAN};
  msg::Owned<humanav_msg_PointCloud> cloud;
  msg::to_cloud_msg(xyz, cv::Mat(), *cloud);
  EXPECT_EQ(cloud->width, 3u);
  EXPECT_EQ(cloud->height, 2u);
  EXPECT_FALSE(cloud->is_dense);
  EXPECT_EQ(msg::validate_cloud(*cloud), "");
  cloud->is_dense = true;
  EXPECT_NE(msg::validate_cloud(*cloud), "");
}

#pragma once
// Point clouds: organized depth-camera clouds <-> PointCloud messages.

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <opencv2/core.hpp>

#include <string>

namespace humanav::msg {

/// Fills a PointCloud from an organized CV_32FC3 cloud (NaN = no reading) and optional CV_8UC3 rgb.
void to_cloud_msg(const cv::Mat& xyz, const cv::Mat& rgb, humanav_msg_PointCloud& cloud);
/// Why a PointCloud message is unusable (empty when fine): sizes, non-finite dense points.
std::string validate_cloud(const humanav_msg_PointCloud& cloud);

}  // namespace humanav::msg

#pragma once
// Conversions between Image messages and cv::Mat.

#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <opencv2/core.hpp>

#include <string>

namespace humanav::msg {

/// Fills an Image message from a Mat: CV_8UC3 as "rgb8" (the Mat must hold RGB order),
/// CV_8UC1 "mono8", CV_16UC1 "mono16" (or "16UC1" when `encoding` says so), CV_32FC1 "32FC1".
void to_image_msg(const cv::Mat& mat, humanav_msg_Image& image, const std::string& encoding = "");

/// Why an Image message is unusable (empty when it is fine): sizes, step, encoding.
std::string validate_image(const humanav_msg_Image& image);

/// A Mat viewing the message's pixels (no copy; valid while the message lives).
/// Throws std::invalid_argument with the reason for a malformed image.
cv::Mat view_image(const humanav_msg_Image& image);

}  // namespace humanav::msg

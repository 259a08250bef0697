#include <humanav/msg/opencv.hpp>

#include <cstring>
#include <stdexcept>

namespace humanav::msg {
namespace {

struct Encoding {
  const char* name;
  int cv_type;
  int bytes_per_pixel;
};

constexpr Encoding kEncodings[] = {
    {"rgb8", CV_8UC3, 3}, {"bgr8", CV_8UC3, 3}, {"mono8", CV_8UC1, 1},
    {"mono16", CV_16UC1, 2}, {"16UC1", CV_16UC1, 2}, {"32FC1", CV_32FC1, 4},
};

const Encoding* find_encoding(std::string_view name) {
  for (const auto& e : kEncodings)
    if (name == e.name) return &e;
  return nullptr;
}

std::string default_encoding(int cv_type) {
  switch (cv_type) {
    case CV_8UC3: return "rgb8";
    case CV_8UC1: return "mono8";
    case CV_16UC1: return "mono16";
    case CV_32FC1: return "32FC1";
  }
  throw std::invalid_argument("unsupported cv::Mat type " + std::to_string(cv_type));
}

}  // namespace

void to_image_msg(const cv::Mat& mat, humanav_msg_Image& image, const std::string& encoding) {
  std::string enc = encoding.empty() ? default_encoding(mat.type()) : encoding;
  const Encoding* e = find_encoding(enc);
  if (!e || e->cv_type != mat.type()) throw std::invalid_argument("encoding " + enc + " does not match the cv::Mat type");
  image.width = static_cast<uint32_t>(mat.cols);
  image.height = static_cast<uint32_t>(mat.rows);
  image.step = static_cast<uint32_t>(mat.cols * e->bytes_per_pixel);
  assign(image.encoding, enc);
  auto data = resize(image.data, size_t{image.step} * image.height);
  for (int r = 0; r < mat.rows; ++r) std::memcpy(&data[size_t(r) * image.step], mat.ptr(r), image.step);
}

std::string validate_image(const humanav_msg_Image& image) {
  const Encoding* e = find_encoding(view(image.encoding));
  if (!e) return "unknown encoding '" + std::string(view(image.encoding)) + "'";
  if (image.width == 0 || image.height == 0) return "empty image (" + std::to_string(image.width) + "x" + std::to_string(image.height) + ")";
  if (image.step < image.width * static_cast<uint32_t>(e->bytes_per_pixel)) return "step " + std::to_string(image.step) + " smaller than a row";
  if (image.data._length != size_t{image.step} * image.height)
    return "data holds " + std::to_string(image.data._length) + " bytes, expected step*height = " +
           std::to_string(size_t{image.step} * image.height);
  return "";
}

cv::Mat view_image(const humanav_msg_Image& image) {
  if (auto reason = validate_image(image); !reason.empty()) throw std::invalid_argument(reason);
  const Encoding* e = find_encoding(view(image.encoding));
  return cv::Mat(static_cast<int>(image.height), static_cast<int>(image.width), e->cv_type, image.data._buffer, image.step);
}

}  // namespace humanav::msg

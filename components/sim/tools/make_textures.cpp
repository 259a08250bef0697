// Writes the image textures of the shipped worlds (components/sim/worlds/textures/*.png):
// posters with bold shapes and text, so that walls carry features for the camera algorithms.
// Deterministic; rerun it only when changing the pictures:  humanav_sim_make_textures <dir>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <iostream>
#include <random>
#include <string>

namespace {

cv::Mat poster(uint32_t seed, const std::string& title, cv::Scalar paper) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, 383), y(30, 255), r(12, 60), c(30, 230);
  cv::Mat img(288, 384, CV_8UC3, paper);
  for (int i = 0; i < 14; ++i) {
    cv::Scalar colour(c(rng), c(rng), c(rng));
    if (i % 3 == 0) cv::circle(img, {x(rng), y(rng)}, r(rng), colour, cv::FILLED, cv::LINE_AA);
    else if (i % 3 == 1) cv::rectangle(img, cv::Rect(x(rng), y(rng), r(rng) * 2, r(rng)), colour, cv::FILLED);
    else cv::line(img, {x(rng), y(rng)}, {x(rng), y(rng)}, colour, 6, cv::LINE_AA);
  }
  cv::rectangle(img, cv::Rect(0, 0, 384, 40), cv::Scalar(40, 40, 40), cv::FILLED);
  cv::putText(img, title, {12, 30}, cv::FONT_HERSHEY_DUPLEX, 0.9, cv::Scalar(240, 240, 240), 2, cv::LINE_AA);
  cv::rectangle(img, cv::Rect(0, 0, 384, 288), cv::Scalar(30, 30, 30), 4);
  return img;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: humanav_sim_make_textures <output dir>\n";
    return 2;
  }
  const std::string dir = argv[1];
  bool ok = cv::imwrite(dir + "/poster_lab.png", poster(11, "HUMANOID LAB", {225, 235, 240})) &&
            cv::imwrite(dir + "/poster_stairs.png", poster(23, "MIND THE STEP", {200, 230, 250})) &&
            cv::imwrite(dir + "/poster_course.png", poster(37, "CLUTTER COURSE", {235, 225, 215}));
  if (!ok) std::cerr << "cannot write into " << dir << "\n";
  return ok ? 0 : 1;
}

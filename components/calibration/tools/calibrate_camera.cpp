// humanav_calibrate_camera <image folder> --board WxH --square S [-o out.yaml]
// Camera-only mode (issue item 7): fx, fy, cx, cy and kappa from checkerboard photos.

#include <humanav/calibration/calibration_io.hpp>
#include <humanav/calibration/camera_calibration.hpp>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <regex>

using namespace humanav::calibration;

namespace {

BoardSize parse_board(const std::string& text) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex(R"((\d+)[xX](\d+))")))
    throw CLI::ValidationError("--board", "expected inner corners as WxH, e.g. 9x6");
  BoardSize board{std::stoi(m[1]), std::stoi(m[2])};
  if (board.columns < 2 || board.rows < 2) throw CLI::ValidationError("--board", "needs at least 2x2 inner corners");
  return board;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Estimates camera intrinsics (fx, fy, cx, cy, kappa of thesis A.11) from checkerboard photos"};
  std::string folder, board_text = "9x6", output = "intrinsics.yaml", loss = "huber";
  double square = 0.025, huber_scale = 2.0;
  app.add_option("folder", folder, "Folder with the checkerboard images")->required()->check(CLI::ExistingDirectory);
  app.add_option("--board", board_text, "Inner corners WxH")->capture_default_str();
  app.add_option("--square", square, "Square size in metres")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("-o,--output", output, "Intrinsics YAML to write")->capture_default_str();
  app.add_option("--loss", loss, "huber or quadratic")->capture_default_str()->check(CLI::IsMember({"huber", "quadratic"}));
  app.add_option("--huber-scale", huber_scale, "Huber scale b in px")->capture_default_str()->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  try {
    CheckerboardSpec spec{parse_board(board_text), square};
    CameraCalibrationOptions options;
    options.loss = loss == "huber" ? Loss::huber : Loss::quadratic;
    options.huber_scale_px = huber_scale;
    const auto images = list_images(folder);
    if (images.empty()) {
      spdlog::error("no images in {}", folder);
      return 1;
    }
    const CameraCalibrationResult result = calibrate_camera_from_images(images, spec, options);
    const auto& k = result.intrinsics;
    std::printf("images: %zu used, %zu skipped\n", result.used_views.size(), result.skipped.size());
    for (const auto& s : result.skipped) std::printf("  skipped %s: %s\n", s.name.c_str(), s.reason.c_str());
    std::printf("%dx%d  fx %.3f  fy %.3f  cx %.3f  cy %.3f  kappa %.5f\n", k.width, k.height, k.fx, k.fy, k.cx, k.cy,
                k.kappa);
    std::printf("corner RMSE %.3f px (OpenCV start %.3f px), %d iterations, %.3f s\n", result.rmse_px,
                result.initial_rmse_px, result.iterations, result.seconds);
    write_intrinsics_yaml(output, result);
    std::printf("wrote %s\n", output.c_str());
  } catch (const CLI::ValidationError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}

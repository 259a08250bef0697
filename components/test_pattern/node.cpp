// test_pattern: publishes colour-bar rgb8 images at a fixed rate (example deployment).
#include <humanav/runtime/component.hpp>
#include <humanav/test_pattern/test_pattern.hpp>
#include <humanav/topics.hpp>

namespace {

struct TestPatternNode {
  TestPatternNode(humanav::runtime::Component& c)
      : width(c.params().get_in_range<uint32_t>("width", 640, 64, 8192, "image width (px)")),
        height(c.params().get_in_range<uint32_t>("height", 480, 1, 8192, "image height (px)")),
        writer(c.participant(), c.params().get<bool>("reliable", false, "publish on the reliable topic variant")
                                    ? humanav::topics::demo_test_pattern_reliable
                                    : humanav::topics::demo_test_pattern) {
    double rate = c.params().get_in_range("rate_hz", 30.0, 0.1, 1000.0, "frames per second");
    max_frames = c.params().get<int64_t>("frames", 0, "stop after this many frames (0: run until stopped)");
    humanav::msg::assign(image->header.frame_id, "test_pattern");
    c.loop().every(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate)), [this, &c] { publish(c); });
  }

  void publish(humanav::runtime::Component& c) {
    humanav::test_pattern::render(*image, width, height, frame);
    image->header.seq = static_cast<uint32_t>(frame);
    image->header.stamp_ns = humanav::runtime::wall_clock_ns();
    writer.write(*image);
    c.count_out();
    if (max_frames > 0 && static_cast<int64_t>(++frame) >= max_frames) c.stop();
    else if (max_frames <= 0) ++frame;
  }

  uint32_t width, height;
  int64_t max_frames = 0;
  uint64_t frame = 0;
  humanav::dds::Writer<humanav_msg_Image> writer;
  humanav::msg::Owned<humanav_msg_Image> image;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "test_pattern",
                                         [](humanav::runtime::Component& c) { c.emplace<TestPatternNode>(c); });
}

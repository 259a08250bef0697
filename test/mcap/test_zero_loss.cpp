// The recorder loses nothing on a reliable topic: 300 rgb8 640x480 images at 30 Hz (10 s,
// 27 MB/s) on demo/test_pattern_reliable, published with the topic's production QoS profile
// from this process while humanav_record runs as its own process; the test counts the
// messages in the file and checks that every frame number is there exactly once.
#include "mcap_test_support.hpp"

#include <humanav/contract/harness.hpp>
#include <humanav/msg/cdr_header.hpp>
#include <humanav/test_pattern/test_pattern.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <iostream>
#include <set>
#include <sstream>

namespace contract = humanav::contract;
namespace mcap = humanav::mcap;
namespace msg = humanav::msg;
namespace topics = humanav::topics;
using namespace humanav::mcap_test;
using Clock = std::chrono::steady_clock;

TEST(RecorderZeroLoss, ReliableImagesAt30HzAreAllRecorded) {
  constexpr uint32_t kImages = 300;
  const auto period = std::chrono::microseconds(33'333);
  int domain = contract::unique_domain();
  contract::Bus bus(domain);
  auto writer = bus.writer(topics::demo_test_pattern_reliable);
  auto path = fresh_recording("zero_loss");
  contract::ComponentUnderTest recorder("humanav_record", domain, "",
                                        {"-o", path.string(), "--topics", "demo/test_pattern_reliable"});
  ASSERT_TRUE(recorder.wait_for_log("recording 1 topics", 15s)) << recorder.output_text();
  ASSERT_TRUE(writer.wait_for_readers(1, 10s)) << recorder.output_text();
  std::this_thread::sleep_for(1s);  // the recorder's reader also matches our writer

  Expectations expect;
  expect.compression = "zstd";
  auto& expected = expect.topics["demo/test_pattern_reliable"];
  msg::Owned<humanav_msg_Image> image;
  msg::assign(image->header.frame_id, "test_pattern");
  uint32_t published = 0;
  auto start = Clock::now();
  for (uint32_t frame = 0; frame < kImages; ++frame) {
    std::this_thread::sleep_until(start + frame * period);
    humanav::test_pattern::render(*image, 640, 480, frame);
    image->header.seq = frame;
    image->header.stamp_ns = dds_time();
    writer.write(*image, image->header.stamp_ns);  // reliable: blocks rather than drop; throws on timeout
    ++published;
    expected.messages.push_back(image_fields(*image, frame % 30 == 0));
    expected.publish_times.push_back(image->header.stamp_ns);
  }
  double publish_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::this_thread::sleep_for(1s);
  recorder.send(SIGINT);
  auto status = recorder.wait_exit(10s);
  ASSERT_TRUE(status && status->success()) << recorder.output_text();

  mcap::Reader reader(path);
  ASSERT_TRUE(reader.indexed()) << problems_text(reader);
  const auto& stats = reader.summary().statistics;
  std::set<uint32_t> frames;
  size_t duplicates = 0;
  while (auto m = reader.next()) {
    auto header = msg::parse_cdr_header(m->data);
    ASSERT_TRUE(header);
    if (!frames.insert(header->seq).second) ++duplicates;
  }
  std::cout << "[ measured ] published " << published << " images in " << publish_s << " s, recorded "
            << stats.message_count << " (" << frames.size() << " distinct frames), file " << fs::file_size(path)
            << " B in " << stats.chunk_count << " chunks\n";
  std::ostringstream missing;
  for (uint32_t f = 0; f < kImages; ++f)
    if (!frames.count(f)) missing << " " << f;
  if (!missing.str().empty()) std::cout << "[ measured ] missing frames:" << missing.str() << "\n";
  EXPECT_TRUE(reader.problems().empty()) << problems_text(reader);
  EXPECT_EQ(stats.message_count, published) << recorder.output_text();
  EXPECT_EQ(frames.size(), published);
  EXPECT_EQ(duplicates, 0u);
  if (!frames.empty()) {
    EXPECT_EQ(*frames.rbegin(), kImages - 1);
  }
  EXPECT_EQ(recorder.output_text().find("DROPPED"), std::string::npos) << recorder.output_text();

  expected.schema = "humanav::msg::Image";
  expected.qos_profile = "command";
  expected.count = published;
  expect.message_count = published;
  expect.write_next_to(path);
}

#include <humanav/contract/harness.hpp>
#include <humanav/dds/raw.hpp>
#include <humanav/dds/reader.hpp>
#include <humanav/dds/wait_loop.hpp>
#include <humanav/dds/writer.hpp>
#include <humanav/msg/cdr_header.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <thread>

using namespace std::chrono_literals;
namespace dds = humanav::dds;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

namespace {

class DdsTest : public ::testing::Test {
 protected:
  int domain = humanav::contract::unique_domain();
  dds::Participant a{static_cast<dds_domainid_t>(domain), humanav::contract::loopback_config()};
  dds::Participant b{static_cast<dds_domainid_t>(domain), humanav::contract::loopback_config()};
};

msg::Owned<humanav_msg_Image> make_image(uint32_t seq, size_t bytes) {
  msg::Owned<humanav_msg_Image> img;
  img->header.seq = seq;
  img->header.stamp_ns = 1000 + seq;
  msg::assign(img->header.frame_id, "camera");
  msg::assign(img->encoding, "mono8");
  img->width = static_cast<uint32_t>(bytes);
  img->height = 1;
  img->step = static_cast<uint32_t>(bytes);
  auto d = msg::resize(img->data, bytes);
  for (size_t i = 0; i < bytes; ++i) d[i] = static_cast<uint8_t>(i * 31 + seq);
  return img;
}

}  // namespace

TEST_F(DdsTest, TypedRoundTripWithOwnedCopies) {
  dds::Writer<humanav_msg_Image> writer(a, topics::demo_test_pattern_reliable);
  dds::Reader<humanav_msg_Image> reader(b, topics::demo_test_pattern_reliable);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  for (uint32_t i = 0; i < 5; ++i) writer.write(*make_image(i, 100000));
  std::vector<dds::Received<humanav_msg_Image>> got;
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (got.size() < 5 && std::chrono::steady_clock::now() < deadline) {
    for (auto& r : reader.take()) got.push_back(std::move(r));
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(got.size(), 5u);
  for (uint32_t i = 0; i < 5; ++i) {
    EXPECT_EQ(got[i].data->header.seq, i);
    EXPECT_EQ(msg::view(got[i].data->header.frame_id), "camera");
    ASSERT_EQ(got[i].data->data._length, 100000u);
    EXPECT_EQ(got[i].data->data._buffer[777], static_cast<uint8_t>(777 * 31 + i));
  }
}

TEST_F(DdsTest, LoanedTakeSeesEverySample) {
  dds::Writer<humanav_msg_Image> writer(a, topics::demo_test_pattern_reliable);
  dds::Reader<humanav_msg_Image> reader(b, topics::demo_test_pattern_reliable);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  for (uint32_t i = 0; i < 3; ++i) writer.write(*make_image(i, 64));
  std::vector<uint32_t> seqs;
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (seqs.size() < 3 && std::chrono::steady_clock::now() < deadline) {
    reader.take_loaned([&](const humanav_msg_Image& img, const dds_sample_info_t&) { seqs.push_back(img.header.seq); });
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(seqs, (std::vector<uint32_t>{0, 1, 2}));
}

TEST_F(DdsTest, LatchedTopicReachesLateJoiner) {
  dds::Writer<humanav_msg_Calibration> writer(a, topics::robot_calibration);
  msg::Owned<humanav_msg_Calibration> c;
  msg::assign(c->camera, "CameraTop");
  c->intrinsics.fx = 555.0;
  writer.write(*c);
  c->intrinsics.fx = 556.0;
  writer.write(*c);
  std::this_thread::sleep_for(100ms);
  dds::Reader<humanav_msg_Calibration> late(b, topics::robot_calibration);
  humanav::contract::Bus bus(domain);
  auto got = bus.wait_for(late, [](const auto&) { return true; }, 5s);
  ASSERT_TRUE(got);
  EXPECT_DOUBLE_EQ(got->data->intrinsics.fx, 556.0);  // keep last 1: only the newest
}

TEST_F(DdsTest, ReliableReaderDoesNotMatchBestEffortWriter) {
  dds::Writer<humanav_msg_Image> writer(a, topics::demo_test_pattern);  // sensor: best effort
  dds::Reader<humanav_msg_Image> reader(b, topics::demo_test_pattern, dds::reader_qos(msg::QosProfile::command));
  dds::Reader<humanav_msg_Image> sensor_reader(b, topics::demo_test_pattern);
  ASSERT_TRUE(sensor_reader.wait_for_writers(1, 5s));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(reader.matched_writers(), 0u);
}

TEST_F(DdsTest, TakeIntoReusesTheCallersBuffers) {
  dds::Writer<humanav_msg_Image> writer(a, topics::demo_test_pattern_reliable);
  dds::Reader<humanav_msg_Image> reader(b, topics::demo_test_pattern_reliable);
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  msg::Owned<humanav_msg_Image> sample;
  msg::resize(sample->data, 10);  // too small: must grow, not truncate
  dds_sample_info_t info;
  const uint8_t* first_buffer = nullptr;
  for (uint32_t i = 0; i < 3; ++i) {
    writer.write(*make_image(i, i == 2 ? 500 : 1000));
    auto deadline = std::chrono::steady_clock::now() + 5s;
    bool got = false;
    while (!(got = reader.take_into(sample, info)) && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(2ms);
    ASSERT_TRUE(got);
    EXPECT_EQ(sample->header.seq, i);
    ASSERT_EQ(sample->data._length, i == 2 ? 500u : 1000u);
    EXPECT_EQ(sample->data._buffer[499], static_cast<uint8_t>(499 * 31 + i));
    if (i == 0) first_buffer = sample->data._buffer;
    else EXPECT_EQ(sample->data._buffer, first_buffer) << "a large enough buffer is reused";
  }
  int each = 0;
  writer.write(*make_image(7, 64));
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (each == 0 && std::chrono::steady_clock::now() < deadline) {
    reader.take_each([&](const humanav_msg_Image& img, const dds_sample_info_t&) { each += img.header.seq == 7; });
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(each, 1);
}

TEST_F(DdsTest, RawWriterAndReaderCarryExactCdr) {
  const auto& topic = *topics::find("demo/test_pattern_reliable");
  dds::Writer<humanav_msg_Image> typed_writer(a, topics::demo_test_pattern_reliable);
  dds::RawReader raw_reader(b, topic);
  ASSERT_TRUE(typed_writer.wait_for_readers(1, 5s));
  typed_writer.write(*make_image(9, 1000), 777'000'000'000);
  std::vector<dds::RawSample> raw;
  auto deadline = std::chrono::steady_clock::now() + 5s;
  while (raw.empty() && std::chrono::steady_clock::now() < deadline) {
    raw_reader.take(raw);
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(raw.size(), 1u);
  EXPECT_EQ(raw[0].source_timestamp_ns, 777'000'000'000);
  auto header = msg::parse_cdr_header(raw[0].cdr);
  ASSERT_TRUE(header);
  EXPECT_EQ(header->seq, 9u);
  EXPECT_EQ(header->frame_id, "camera");

  // Republish the bytes raw; a typed reader must decode the same sample, the raw one the same bytes.
  dds::RawWriter raw_writer(a, topic);
  dds::Reader<humanav_msg_Image> typed_reader(b, topics::demo_test_pattern_reliable);
  dds::RawReader raw_reader2(b, topic);
  ASSERT_TRUE(raw_writer.wait_for_readers(3, 5s));
  raw_writer.write(raw[0].cdr, 888'000'000'000);
  humanav::contract::Bus bus(domain);
  auto typed = bus.wait_for(typed_reader, [](const auto&) { return true; }, 5s);
  ASSERT_TRUE(typed);
  EXPECT_EQ(typed->data->header.seq, 9u);
  EXPECT_EQ(typed->data->data._buffer[500], static_cast<uint8_t>(500 * 31 + 9));
  EXPECT_EQ(typed->info.source_timestamp, 888'000'000'000);
  std::vector<dds::RawSample> again;
  deadline = std::chrono::steady_clock::now() + 5s;
  while (again.empty() && std::chrono::steady_clock::now() < deadline) {
    raw_reader2.take(again);
    std::this_thread::sleep_for(5ms);
  }
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].cdr, raw[0].cdr);
}

TEST_F(DdsTest, RawWriterRejectsMalformedCdr) {
  dds::RawWriter raw_writer(a, *topics::find("demo/test_pattern_reliable"));
  std::vector<uint8_t> garbage{0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x7f};
  EXPECT_THROW(raw_writer.write(garbage, 1), dds::DdsError);
  EXPECT_THROW(raw_writer.write(std::vector<uint8_t>{0, 1}, 1), dds::DdsError);
}

TEST_F(DdsTest, WaitLoopDispatchesDataAndTimersAndStopsFromAnotherThread) {
  dds::Writer<humanav_msg_Image> writer(a, topics::demo_test_pattern_reliable);
  dds::Reader<humanav_msg_Image> reader(b, topics::demo_test_pattern_reliable);
  dds::WaitLoop loop(b);
  int received = 0, ticks = 0;
  loop.on_data(reader, [&](const humanav_msg_Image&, const dds_sample_info_t&) { ++received; });
  loop.every(10ms, [&] { ++ticks; });
  ASSERT_TRUE(writer.wait_for_readers(1, 5s));
  for (uint32_t i = 0; i < 4; ++i) writer.write(*make_image(i, 16));
  std::thread stopper([&] {
    std::this_thread::sleep_for(300ms);
    loop.stop();
  });
  auto start = std::chrono::steady_clock::now();
  loop.run();
  auto elapsed = std::chrono::steady_clock::now() - start;
  stopper.join();
  EXPECT_EQ(received, 4);
  EXPECT_GE(ticks, 5);
  EXPECT_LT(elapsed, 1300ms);
}

TEST(DdsErrors, CarryTheReturnCode) {
  try {
    dds::Participant p(3, "/no/such/config.xml");
    FAIL() << "expected DdsError";
  } catch (const dds::DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    EXPECT_NE(std::string(e.what()).find("/no/such/config.xml"), std::string::npos);
  }
  try {
    dds::Participant p(4, "<CycloneDDS><Domain><NoSuchElement/></Domain></CycloneDDS>");
    FAIL() << "expected DdsError";
  } catch (const dds::DdsError& e) {
    EXPECT_LT(e.code(), 0);
    EXPECT_NE(std::string(e.what()).find("dds_create_domain"), std::string::npos);
  }
}

TEST(DdsQos, ProfilesMatchTheTopicTable) {
  auto sensor = dds::reader_qos(msg::QosProfile::sensor);
  dds_reliability_kind_t rel;
  dds_duration_t blocking;
  ASSERT_TRUE(dds_qget_reliability(sensor.get(), &rel, &blocking));
  EXPECT_EQ(rel, DDS_RELIABILITY_BEST_EFFORT);
  auto latched = dds::reader_qos(msg::QosProfile::latched);
  dds_durability_kind_t dur;
  ASSERT_TRUE(dds_qget_durability(latched.get(), &dur));
  EXPECT_EQ(dur, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_history_kind_t hist;
  int32_t depth;
  auto command = dds::reader_qos(msg::QosProfile::command, 50);
  ASSERT_TRUE(dds_qget_history(command.get(), &hist, &depth));
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 50);
}

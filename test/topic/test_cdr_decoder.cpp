// humanav_cdr decoding bytes that Cyclone serialized: a zero sample of every IDL type, filled
// samples of the types that use each construct, big endian, and damaged data.
#include "cyclone_cdr.hpp"

#include <humanav/cdr/decoder.hpp>
#include <humanav/cdr/printer.hpp>
#include <humanav/contract/harness.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/msg/types.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>

namespace cdr = humanav::cdr;
namespace msg = humanav::msg;
using humanav::test::CdrBuilder;
using humanav::test::serialize_with_cyclone;

namespace {

class CdrDecoderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    participant_ = std::make_unique<humanav::dds::Participant>(humanav::contract::unique_domain(),
                                                               humanav::contract::loopback_config());
  }
  static void TearDownTestSuite() { participant_.reset(); }

  template <msg::IdlType T>
  cdr::Value round_trip(const msg::Owned<T>& sample) {
    bytes_ = serialize_with_cyclone(*participant_, *sample);
    return cdr::decode(struct_of(msg::TypeSupport<T>::name), bytes_);
  }

  // One parsed schema per type, kept for the values that point into it.
  static const cdr::StructType& struct_of(std::string_view type_name) {
    static std::map<std::string, cdr::Schema, std::less<>> schemas;
    auto it = schemas.find(type_name);
    if (it == schemas.end())
      it = schemas.emplace(std::string(type_name), cdr::Schema::parse(msg::find_type(type_name)->schema)).first;
    return it->second.get_struct(type_name);
  }

  static std::unique_ptr<humanav::dds::Participant> participant_;
  std::vector<uint8_t> bytes_;  // of the last round trip
};

std::unique_ptr<humanav::dds::Participant> CdrDecoderTest::participant_;

void fill_header(humanav_msg_Header& h, int64_t stamp, const char* frame, uint32_t seq) {
  h.stamp_ns = stamp;
  msg::assign(h.frame_id, frame);
  h.seq = seq;
}

// Every scalar zero, every string empty, every sequence empty: what a zeroed C sample holds.
void expect_zero(const cdr::Value& v, const std::string& path) {
  const cdr::Type& t = v.type();
  switch (t.kind) {
    case cdr::Type::Kind::structure:
      for (size_t i = 0; i < v.members().size(); ++i)
        expect_zero(v.members()[i], path + "." + t.structure->members[i].name);
      break;
    case cdr::Type::Kind::sequence: EXPECT_EQ(v.size(), 0u) << path; break;
    case cdr::Type::Kind::array:
      ASSERT_EQ(v.size(), t.length) << path;
      for (size_t i = 0; i < v.size(); ++i) expect_zero(v.element(i), path + "[" + std::to_string(i) + "]");
      break;
    case cdr::Type::Kind::string: EXPECT_EQ(v.as_string(), "") << path; break;
    case cdr::Type::Kind::enumeration: EXPECT_EQ(v.as_uint(), 0u) << path; break;
    case cdr::Type::Kind::primitive:
      switch (t.primitive) {
        case cdr::Primitive::boolean: EXPECT_FALSE(v.as_bool()) << path; break;
        case cdr::Primitive::float32:
        case cdr::Primitive::float64: EXPECT_EQ(v.as_double(), 0.0) << path; break;
        case cdr::Primitive::char8:
        case cdr::Primitive::int8:
        case cdr::Primitive::int16:
        case cdr::Primitive::int32:
        case cdr::Primitive::int64: EXPECT_EQ(v.as_int(), 0) << path; break;
        default: EXPECT_EQ(v.as_uint(), 0u) << path;
      }
  }
}

}  // namespace

TEST_F(CdrDecoderTest, ZeroSampleOfEveryTypeDecodesToZeros) {
  ASSERT_GE(msg::all_types().size(), 30u);
  for (const auto& type : msg::all_types()) {
    SCOPED_TRACE(std::string(type.name));
    void* sample = dds_alloc(type.descriptor->m_size);  // zeroed: NULL strings serialize as ""
    auto bytes = serialize_with_cyclone(*participant_, type, sample);
    dds_sample_free(sample, type.descriptor, DDS_FREE_ALL);
    ASSERT_GE(bytes.size(), 4u);
    EXPECT_EQ(bytes[0], 0);
    EXPECT_EQ(bytes[1], 1);  // XCDR1 little endian
    // decode() also fails when bytes are left over, so this checks that the schema consumed the payload.
    cdr::Value value = cdr::decode(struct_of(type.name), bytes);
    expect_zero(value, std::string(type.name));
  }
}

TEST_F(CdrDecoderTest, Image) {
  msg::Owned<humanav_msg_Image> img;
  fill_header(img->header, -5, "CameraTop_optical", 4'000'000'000u);
  img->height = 480;
  img->width = 640;
  msg::assign(img->encoding, "rgb8");
  img->step = 1920;
  auto data = msg::resize(img->data, 921600);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 7 % 251);

  cdr::Value v = round_trip(img);
  EXPECT_EQ(v["header"]["stamp_ns"].as_int(), -5);
  EXPECT_EQ(v["header"]["frame_id"].as_string(), "CameraTop_optical");
  EXPECT_EQ(v["header"]["seq"].as_uint(), 4'000'000'000u);
  EXPECT_EQ(v["height"].as_uint(), 480u);
  EXPECT_EQ(v["width"].as_uint(), 640u);
  EXPECT_EQ(v["encoding"].as_string(), "rgb8");
  EXPECT_EQ(v["step"].as_uint(), 1920u);
  EXPECT_EQ(v["data"].to_vector<uint8_t>(), std::vector<uint8_t>(data.begin(), data.end()));
}

TEST_F(CdrDecoderTest, PointCloudKeepsFloatBitsIncludingNaN) {
  msg::Owned<humanav_msg_PointCloud> pc;
  fill_header(pc->header, 77, "rgbd_optical", 1);
  pc->height = 240;
  pc->width = 320;
  pc->is_dense = false;
  auto xyz = msg::resize(pc->xyz, 320 * 240 * 3);
  for (size_t i = 0; i < xyz.size(); ++i) xyz[i] = static_cast<float>(i) * 0.001f - 3.0f;
  xyz[0] = std::numeric_limits<float>::quiet_NaN();
  const uint8_t rgb[] = {10, 20, 30};
  msg::assign(pc->rgb, std::span<const uint8_t>(rgb));

  cdr::Value v = round_trip(pc);
  EXPECT_FALSE(v["is_dense"].as_bool());
  auto decoded = v["xyz"].to_vector<float>();
  ASSERT_EQ(decoded.size(), xyz.size());
  EXPECT_EQ(std::memcmp(decoded.data(), xyz.data(), xyz.size_bytes()), 0);
  EXPECT_TRUE(std::isnan(v["xyz"].element(0).as_double()));
  EXPECT_EQ(v["rgb"].to_vector<uint8_t>(), (std::vector<uint8_t>{10, 20, 30}));
}

TEST_F(CdrDecoderTest, JointStateWithSequencesOfStringsAndDoubles) {
  msg::Owned<humanav_msg_JointState> js;
  fill_header(js->header, 1, "torso", 2);
  auto names = msg::resize(js->name, 3);
  msg::assign(names[0], "HeadYaw");
  msg::assign(names[1], "HeadPitch");
  msg::assign(names[2], "");
  const double positions[] = {0.25, -1.5, 3.0e-9};
  msg::assign(js->position, std::span<const double>(positions));

  cdr::Value v = round_trip(js);
  ASSERT_EQ(v["name"].size(), 3u);
  EXPECT_EQ(v["name"][0].as_string(), "HeadYaw");
  EXPECT_EQ(v["name"][1].as_string(), "HeadPitch");
  EXPECT_EQ(v["name"][2].as_string(), "");
  EXPECT_EQ(v["position"].to_vector<double>(), (std::vector<double>{0.25, -1.5, 3.0e-9}));
  EXPECT_EQ(v["velocity"].size(), 0u);
}

TEST_F(CdrDecoderTest, CalibrationWithNestedStructsEnumsAndSequencesOfStructs) {
  msg::Owned<humanav_msg_Calibration> c;
  fill_header(c->header, 10, "Head", 3);
  msg::assign(c->robot_model, "nao_v5");
  msg::assign(c->camera, "CameraTop");
  c->intrinsics = {640, 480, 555.5, 556.5, 320.25, 240.75, -0.125};
  c->camera_in_head.translation = {0.05, 0.0, 0.06};
  c->camera_in_head.rotation = {0.0, 0.0, 0.0, 1.0};
  auto offsets = msg::resize(c->joint_offsets, 2);
  msg::assign(offsets[0].joint, "HeadYaw");
  offsets[0].offset = 0.01;
  msg::assign(offsets[1].joint, "HeadPitch");
  offsets[1].offset = -0.02;
  auto markers = msg::resize(c->markers, 1);
  msg::assign(markers[0].end_effector, "LHand");
  msg::assign(markers[0].link, "LWristYaw");
  markers[0].position = {0.1, 0.2, 0.3};
  c->rmse_px = 0.75;
  c->num_observations = 120;
  c->state = humanav_msg_CALIBRATION_CALIBRATED;
  auto names = msg::resize(c->covariance.parameter_names, 2);
  msg::assign(names[0], "fx");
  msg::assign(names[1], "fy");
  const double cov[] = {1.0, 0.5, 0.5, 2.0};
  msg::assign(c->covariance.values, std::span<const double>(cov));

  cdr::Value v = round_trip(c);
  EXPECT_EQ(v["robot_model"].as_string(), "nao_v5");
  EXPECT_EQ(v["intrinsics"]["width"].as_uint(), 640u);
  EXPECT_EQ(v["intrinsics"]["kappa"].as_double(), -0.125);
  EXPECT_EQ(v["camera_in_head"]["translation"]["z"].as_double(), 0.06);
  EXPECT_EQ(v["camera_in_head"]["rotation"]["w"].as_double(), 1.0);
  ASSERT_EQ(v["joint_offsets"].size(), 2u);
  EXPECT_EQ(v["joint_offsets"][1]["joint"].as_string(), "HeadPitch");
  EXPECT_EQ(v["joint_offsets"][1]["offset"].as_double(), -0.02);
  EXPECT_EQ(v["markers"][0]["link"].as_string(), "LWristYaw");
  EXPECT_EQ(v["markers"][0]["position"]["y"].as_double(), 0.2);
  EXPECT_EQ(v["rmse_px"].as_double(), 0.75);
  EXPECT_EQ(v["num_observations"].as_uint(), 120u);
  EXPECT_EQ(v["state"].enumerator(), "CALIBRATION_CALIBRATED");
  EXPECT_EQ(v["covariance"]["parameter_names"][1].as_string(), "fy");
  EXPECT_EQ(v["covariance"]["values"].to_vector<double>(), (std::vector<double>{1.0, 0.5, 0.5, 2.0}));
}

TEST_F(CdrDecoderTest, PoseEstimateWithFixedArray) {
  msg::Owned<humanav_msg_PoseEstimate> p;
  fill_header(p->header, 5, "map", 6);
  p->pose.position = {1.0, 2.0, 0.0};
  p->pose.orientation = {0.0, 0.0, 0.7071, 0.7071};
  for (int i = 0; i < 36; ++i) p->covariance[i] = i * 0.5;

  cdr::Value v = round_trip(p);
  EXPECT_EQ(v["pose"]["orientation"]["z"].as_double(), 0.7071);
  auto cov = v["covariance"].to_vector<double>();
  ASSERT_EQ(cov.size(), 36u);
  for (int i = 0; i < 36; ++i) EXPECT_EQ(cov[i], i * 0.5);
  EXPECT_EQ(v["covariance"].type().describe(), "double[36]");
}

TEST_F(CdrDecoderTest, HealthWithKeyNegativeAndLargeIntegers) {
  msg::Owned<humanav_msg_Health> h;
  fill_header(h->header, 9, "", 1);
  msg::assign(h->component, "stream_monitor");
  msg::assign(h->host, "robot");
  h->pid = -42;
  h->state = humanav_msg_HEALTH_DEGRADED;
  msg::assign(h->message, "slow \"camera\"\n");
  h->uptime_s = 12.5;
  h->samples_in = (uint64_t{1} << 63) + 5;
  h->samples_out = 7;

  cdr::Value v = round_trip(h);
  EXPECT_EQ(v["component"].as_string(), "stream_monitor");
  EXPECT_EQ(v["pid"].as_int(), -42);
  EXPECT_EQ(v["state"].enumerator(), "HEALTH_DEGRADED");
  EXPECT_EQ(v["message"].as_string(), "slow \"camera\"\n");
  EXPECT_EQ(v["samples_in"].as_uint(), (uint64_t{1} << 63) + 5);
  EXPECT_EQ(v["samples_out"].as_uint(), 7u);
}

TEST_F(CdrDecoderTest, AudioChunkWithSixteenBitAlignment) {
  msg::Owned<humanav_msg_AudioChunk> a;
  fill_header(a->header, 3, "mic", 0);
  a->sample_rate = 16000;
  a->channels = 2;
  const int16_t samples[] = {-32768, 32767, 0, -1, 5};
  msg::assign(a->samples, std::span<const int16_t>(samples));

  cdr::Value v = round_trip(a);
  EXPECT_EQ(v["sample_rate"].as_uint(), 16000u);
  EXPECT_EQ(v["channels"].as_uint(), 2u);
  EXPECT_EQ(v["samples"].to_vector<int16_t>(), (std::vector<int16_t>{-32768, 32767, 0, -1, 5}));
}

TEST_F(CdrDecoderTest, OccupancyGridWithSignedBytes) {
  msg::Owned<humanav_msg_OccupancyGrid> g;
  fill_header(g->header, 1, "map", 1);
  g->resolution = 0.05;
  g->width = 2;
  g->height = 2;
  g->origin.position = {-1.0, -2.0, 0.0};
  const int8_t cells[] = {-1, 0, 100, 50};
  msg::assign(g->data, std::span<const int8_t>(cells));

  cdr::Value v = round_trip(g);
  EXPECT_EQ(v["origin"]["position"]["y"].as_double(), -2.0);
  EXPECT_EQ(v["data"].to_vector<int8_t>(), (std::vector<int8_t>{-1, 0, 100, 50}));
  EXPECT_EQ(v["data"].element(0).as_int(), -1);
}

TEST_F(CdrDecoderTest, OctoMapWithBoolean) {
  msg::Owned<humanav_msg_OctoMap> m;
  fill_header(m->header, 1, "map", 1);
  msg::assign(m->id, "OcTree");
  m->resolution = 0.1;
  m->binary = true;
  const uint8_t tree[] = {1, 2, 3};
  msg::assign(m->data, std::span<const uint8_t>(tree));

  cdr::Value v = round_trip(m);
  EXPECT_EQ(v["id"].as_string(), "OcTree");
  EXPECT_TRUE(v["binary"].as_bool());
  EXPECT_EQ(v["data"].to_vector<uint8_t>(), (std::vector<uint8_t>{1, 2, 3}));
}

TEST_F(CdrDecoderTest, FootstepCommandWithEnumsInsideSequenceElements) {
  msg::Owned<humanav_msg_FootstepCommand> f;
  fill_header(f->header, 1, "l_sole", 1);
  f->id = 7;
  f->replace = true;
  auto steps = msg::resize(f->steps, 2);
  steps[0] = {humanav_msg_FOOT_RIGHT, {0.1, -0.05, 0.2}, humanav_msg_STEP_OVER, 0.03};
  steps[1] = {humanav_msg_FOOT_LEFT, {0.0, 0.1, 0.0}, humanav_msg_STEP_PLANAR, 0.0};

  cdr::Value v = round_trip(f);
  EXPECT_TRUE(v["replace"].as_bool());
  ASSERT_EQ(v["steps"].size(), 2u);
  EXPECT_EQ(v["steps"][0]["swing_foot"].enumerator(), "FOOT_RIGHT");
  EXPECT_EQ(v["steps"][0]["displacement"]["y"].as_double(), -0.05);
  EXPECT_EQ(v["steps"][0]["action"].enumerator(), "STEP_OVER");
  EXPECT_EQ(v["steps"][0]["height"].as_double(), 0.03);
  EXPECT_EQ(v["steps"][1]["swing_foot"].enumerator(), "FOOT_LEFT");
}

TEST_F(CdrDecoderTest, JointTrajectoryWithSequencesInsideSequenceElements) {
  msg::Owned<humanav_msg_JointTrajectory> t;
  fill_header(t->header, 1, "torso", 1);
  t->id = 3;
  auto names = msg::resize(t->joint_names, 2);
  msg::assign(names[0], "LShoulderPitch");
  msg::assign(names[1], "LElbowRoll");
  auto points = msg::resize(t->points, 2);
  const double p0[] = {0.1, 0.2};
  const double p1[] = {0.3};
  msg::assign(points[0].positions, std::span<const double>(p0));
  points[0].time_from_start_ns = 500'000'000;
  msg::assign(points[1].positions, std::span<const double>(p1));
  points[1].time_from_start_ns = 1'000'000'000;

  cdr::Value v = round_trip(t);
  EXPECT_EQ(v["joint_names"][1].as_string(), "LElbowRoll");
  EXPECT_EQ(v["points"][0]["positions"].to_vector<double>(), (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(v["points"][0]["time_from_start_ns"].as_int(), 500'000'000);
  EXPECT_EQ(v["points"][1]["positions"].to_vector<double>(), (std::vector<double>{0.3}));
  EXPECT_EQ(v["points"][1]["time_from_start_ns"].as_int(), 1'000'000'000);
}

TEST_F(CdrDecoderTest, ClockWithoutHeader) {
  msg::Owned<humanav_msg_Clock> c;
  c->now_ns = 123'456'789'012;
  c->real_time_factor = 0.98;
  cdr::Value v = round_trip(c);
  EXPECT_EQ(v["now_ns"].as_int(), 123'456'789'012);
  EXPECT_EQ(v["real_time_factor"].as_double(), 0.98);
}

TEST_F(CdrDecoderTest, HandMadeLittleEndianBytesMatchCyclone) {
  // Validates CdrBuilder (used for the big-endian test below) against Cyclone's own output.
  msg::Owned<humanav_msg_WalkStatus> w;
  fill_header(w->header, 123'456'789'012, "odom", 3);
  w->command_id = 9;
  w->state = humanav_msg_WALK_WALKING;
  w->steps_done = 4;
  w->steps_queued = 2;
  w->stance_foot = humanav_msg_FOOT_RIGHT;
  msg::assign(w->reason, "ok");
  round_trip(w);

  CdrBuilder le(true);
  le.put<int64_t>(123'456'789'012).string("odom").put<uint32_t>(3);
  le.put<uint32_t>(9).put<uint32_t>(1).put<uint32_t>(4).put<uint32_t>(2).put<uint32_t>(1).string("ok");
  ASSERT_GE(bytes_.size(), le.bytes().size());
  EXPECT_TRUE(std::equal(le.bytes().begin() + 4, le.bytes().end(), bytes_.begin() + 4));
}

TEST_F(CdrDecoderTest, BigEndianDecodesToTheSameValues) {
  auto schema = cdr::Schema::parse(R"(
    module t {
      enum E { A, B, C };
      struct Inner { int16 x; double y; };
      struct All {
        boolean b; char c; octet o; int8 i8; uint8 u8; int16 i16; uint16 u16; int32 i32; uint32 u32;
        int64 i64; uint64 u64; float f; double d; E e; sequence<int16> s16; double arr[2];
        sequence<Inner> inners; string s;
      };
    };)");
  const auto& all = schema.get_struct("t::All");
  auto encode = [](bool little) {
    CdrBuilder b(little);
    b.put<uint8_t>(1).put<char>('Z').put<uint8_t>(200).put<int8_t>(-7).put<uint8_t>(250);
    b.put<int16_t>(-30000).put<uint16_t>(60000).put<int32_t>(-2'000'000'000).put<uint32_t>(4'000'000'000u);
    b.put<int64_t>(-9'000'000'000'000'000'000).put<uint64_t>(18'000'000'000'000'000'000u);
    b.put<float>(1.5f).put<double>(-2.25).put<uint32_t>(2);
    b.put<uint32_t>(3).put<int16_t>(-1).put<int16_t>(2).put<int16_t>(-3);
    b.put<double>(0.5).put<double>(-0.5);
    b.put<uint32_t>(2).put<int16_t>(11).put<double>(1.25).put<int16_t>(-11).put<double>(-1.25);
    b.string("big");
    return b.bytes();
  };
  cdr::Value le = cdr::decode(all, encode(true));
  cdr::Value be = cdr::decode(all, encode(false));
  EXPECT_EQ(cdr::to_yaml(be), cdr::to_yaml(le));
  EXPECT_TRUE(be["b"].as_bool());
  EXPECT_EQ(be["c"].as_int(), 'Z');
  EXPECT_EQ(be["o"].as_uint(), 200u);
  EXPECT_EQ(be["i8"].as_int(), -7);
  EXPECT_EQ(be["u8"].as_uint(), 250u);
  EXPECT_EQ(be["i16"].as_int(), -30000);
  EXPECT_EQ(be["u16"].as_uint(), 60000u);
  EXPECT_EQ(be["i32"].as_int(), -2'000'000'000);
  EXPECT_EQ(be["u32"].as_uint(), 4'000'000'000u);
  EXPECT_EQ(be["i64"].as_int(), -9'000'000'000'000'000'000);
  EXPECT_EQ(be["u64"].as_uint(), 18'000'000'000'000'000'000u);
  EXPECT_EQ(be["f"].as_double(), 1.5);
  EXPECT_EQ(be["d"].as_double(), -2.25);
  EXPECT_EQ(be["e"].enumerator(), "C");
  EXPECT_EQ(be["s16"].to_vector<int16_t>(), (std::vector<int16_t>{-1, 2, -3}));
  EXPECT_EQ(be["arr"].to_vector<double>(), (std::vector<double>{0.5, -0.5}));
  EXPECT_EQ(be["inners"][1]["x"].as_int(), -11);
  EXPECT_EQ(be["inners"][1]["y"].as_double(), -1.25);
  EXPECT_EQ(be["s"].as_string(), "big");
}

TEST_F(CdrDecoderTest, EveryTruncationIsADecodeError) {
  msg::Owned<humanav_msg_Calibration> c;
  fill_header(c->header, 10, "Head", 3);
  msg::assign(c->robot_model, "nao_v5");
  auto offsets = msg::resize(c->joint_offsets, 2);
  msg::assign(offsets[0].joint, "HeadYaw");
  msg::assign(offsets[1].joint, "HeadPitch");
  auto names = msg::resize(c->covariance.parameter_names, 1);
  msg::assign(names[0], "fx");
  round_trip(c);
  const auto& type = struct_of("humanav::msg::Calibration");
  ASSERT_NO_THROW(cdr::decode(type, bytes_));
  // Up to 3 bytes at the end may be padding; any shorter prefix misses data.
  for (size_t length = 0; length + 3 < bytes_.size(); ++length) {
    std::span<const uint8_t> prefix(bytes_.data(), length);
    try {
      cdr::decode(type, prefix);
      ADD_FAILURE() << "a prefix of " << length << " of " << bytes_.size() << " bytes decoded";
    } catch (const cdr::DecodeError& e) {
      EXPECT_LE(e.offset(), std::max<size_t>(length, 4)) << e.what();
    }
  }
}

TEST_F(CdrDecoderTest, TruncationNamesTheFieldAndTheOffset) {
  msg::Owned<humanav_msg_Image> img;
  fill_header(img->header, 1, "CameraTop_optical", 2);
  round_trip(img);
  // payload: stamp_ns (bytes 4..11), frame_id length (12..15) = 18, then 18 bytes of text.
  std::span<const uint8_t> cut(bytes_.data(), 4 + 8 + 4 + 5);
  try {
    cdr::decode(struct_of("humanav::msg::Image"), cut);
    FAIL() << "expected a DecodeError";
  } catch (const cdr::DecodeError& e) {
    EXPECT_EQ(e.field(), "header.frame_id");
    EXPECT_EQ(e.offset(), 16u);
    EXPECT_NE(std::string(e.what()).find("header.frame_id at byte 16"), std::string::npos) << e.what();
  }
}

TEST_F(CdrDecoderTest, ImpossibleSequenceLengthIsRejectedBeforeAllocating) {
  msg::Owned<humanav_msg_Image> img;
  fill_header(img->header, 1, "c", 2);
  msg::assign(img->encoding, "mono8");
  const uint8_t pixels[] = {1, 2, 3, 4};
  msg::assign(img->data, std::span<const uint8_t>(pixels));
  round_trip(img);
  // The data length is the last uint32 before the 4 pixels (no padding: 4 pixels fill the payload).
  size_t length_at = bytes_.size() - 4 - 4;
  uint32_t huge = 0xfffffff0u;
  std::memcpy(&bytes_[length_at], &huge, 4);
  try {
    cdr::decode(struct_of("humanav::msg::Image"), bytes_);
    FAIL() << "expected a DecodeError";
  } catch (const cdr::DecodeError& e) {
    EXPECT_EQ(e.field(), "data");
    EXPECT_NE(std::string(e.what()).find("sequence length 4294967280"), std::string::npos) << e.what();
  }
}

TEST_F(CdrDecoderTest, RejectsForeignEncodingsAndMismatchedSchemas) {
  msg::Owned<humanav_msg_Image> img;
  fill_header(img->header, 1, "c", 2);
  round_trip(img);
  auto xcdr2 = bytes_;
  xcdr2[1] = 0x07;  // PLAIN_CDR2 little endian
  EXPECT_THROW(cdr::decode(struct_of("humanav::msg::Image"), xcdr2), cdr::DecodeError);
  try {
    cdr::decode(struct_of("humanav::msg::Header"), bytes_);  // an Image read as a Header
    FAIL() << "expected a DecodeError";
  } catch (const cdr::DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("bytes are left"), std::string::npos) << e.what();
  }
  EXPECT_THROW(cdr::decode(struct_of("humanav::msg::Image"), std::span<const uint8_t>(bytes_.data(), 2)),
               cdr::DecodeError);
}

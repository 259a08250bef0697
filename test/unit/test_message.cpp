#include <humanav/msg/cdr_header.hpp>
#include <humanav/msg/message.hpp>
#include <humanav/topics.hpp>

#include <gtest/gtest.h>

#include <cstring>

namespace msg = humanav::msg;

TEST(Message, StringsAndSequencesAreOwned) {
  msg::Owned<humanav_msg_JointState> js;
  msg::assign(js->header.frame_id, "torso");
  msg::assign(js->header.frame_id, "Head");  // replacing frees the old text
  EXPECT_EQ(msg::view(js->header.frame_id), "Head");
  for (const char* name : {"HeadYaw", "HeadPitch", "LShoulderPitch"}) msg::assign(msg::push_back(js->name), name);
  std::vector<double> q{0.1, -0.2, 0.3};
  msg::assign(js->position, std::span<const double>(q));
  ASSERT_EQ(js->name._length, 3u);
  EXPECT_EQ(msg::view(js->name._buffer[2]), "LShoulderPitch");
  EXPECT_DOUBLE_EQ(msg::view(js->position)[1], -0.2);
}

TEST(Message, ResizeKeepsElementsAndZeroesNewOnes) {
  msg::Owned<humanav_msg_Image> img;
  auto a = msg::resize(img->data, 3);
  a[0] = 7;
  auto b = msg::resize(img->data, 10);
  EXPECT_EQ(b[0], 7);
  EXPECT_EQ(b[9], 0);
  msg::resize(img->data, 2);
  EXPECT_EQ(img->data._length, 2u);
  EXPECT_GE(img->data._maximum, 10u);
}

TEST(Message, MoveTransfersOwnership) {
  msg::Owned<humanav_msg_Image> a;
  msg::assign(a->encoding, "rgb8");
  msg::Owned<humanav_msg_Image> b(std::move(a));
  EXPECT_EQ(msg::view(b->encoding), "rgb8");
  EXPECT_EQ(a->encoding, nullptr);
}

TEST(TopicTable, EveryTopicHasItsTypeAndSchema) {
  ASSERT_FALSE(humanav::topics::all().empty());
  for (const auto& t : humanav::topics::all()) {
    ASSERT_NE(t.type, nullptr) << t.name;
    EXPECT_EQ(t.type->name, t.type_name);
    EXPECT_NE(t.type->schema.find("struct " + std::string(t.type_name.substr(t.type_name.rfind(':') + 1))),
              std::string::npos)
        << t.name;
    EXPECT_EQ(t.type->schema.find("#include"), std::string::npos) << "schema must be self-contained";
  }
  EXPECT_EQ(humanav::topics::find("camera/top/image")->qos, msg::QosProfile::sensor);
  EXPECT_EQ(humanav::topics::find("robot/calibration")->qos, msg::QosProfile::latched);
  EXPECT_EQ(humanav::topics::find("no/such/topic"), nullptr);
  EXPECT_EQ(humanav::topics::camera_top_image.name, "camera/top/image");
}

TEST(CdrHeader, ParsesLittleEndianHeader) {
  // encapsulation CDR_LE, int64 stamp, string "map", pad to 4, uint32 seq
  std::vector<uint8_t> cdr{0, 1, 0, 0};
  int64_t stamp = 123456789012345;
  auto put = [&](const void* p, size_t n) {
    auto b = static_cast<const uint8_t*>(p);
    cdr.insert(cdr.end(), b, b + n);
  };
  put(&stamp, 8);
  uint32_t len = 4;
  put(&len, 4);
  put("map", 4);
  uint32_t seq = 42;
  put(&seq, 4);
  auto h = msg::parse_cdr_header(cdr);
  ASSERT_TRUE(h);
  EXPECT_EQ(h->stamp_ns, stamp);
  EXPECT_EQ(h->frame_id, "map");
  EXPECT_EQ(h->seq, 42u);
  cdr.resize(10);
  EXPECT_FALSE(msg::parse_cdr_header(cdr));
  EXPECT_FALSE(msg::parse_cdr_header(std::vector<uint8_t>{7, 7, 7, 7}));
}

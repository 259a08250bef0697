// The YAML-like output of humanav_cdr and field-path selection, on hand-made CDR.
#include "cyclone_cdr.hpp"

#include <humanav/cdr/decoder.hpp>
#include <humanav/cdr/printer.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace cdr = humanav::cdr;
using humanav::test::CdrBuilder;

namespace {

constexpr const char* kSchema = R"(
module demo {
  struct Header { int64 stamp_ns; string frame_id; uint32 seq; };
  enum Mode { MODE_OFF, MODE_ON };
  struct Pose2D { double x; double y; double theta; };
  struct Sample {
    Header header;
    Mode mode;
    boolean ok;
    char letter;
    float ratio;
    sequence<string> names;
    sequence<Pose2D> poses;
    double covariance[4];
    sequence<uint8> data;
    sequence<sequence<int8> > rows;
  };
};
)";

class CdrPrinterTest : public ::testing::Test {
 protected:
  CdrPrinterTest() : schema_(cdr::Schema::parse(kSchema)), type_(schema_.get_struct("demo::Sample")) {}

  // header{42, "map", 7}, MODE_ON, true, 'x', 0.1f, ["a", "b \"q\""], 3 poses, covariance 1..4,
  // `data_size` bytes 0, 1, 2, ..., rows [[1, -2], []]
  cdr::Value sample(size_t data_size = 3) const {
    CdrBuilder b(true);
    b.put<int64_t>(42).string("map").put<uint32_t>(7);
    b.put<uint32_t>(1).put<uint8_t>(1).put<char>('x').put<float>(0.1f);
    b.put<uint32_t>(2).string("a").string("b \"q\"");
    b.put<uint32_t>(3);
    for (int i = 0; i < 3; ++i) b.put<double>(i).put<double>(-i).put<double>(0.5 * i);
    for (int i = 1; i <= 4; ++i) b.put<double>(i);
    b.put<uint32_t>(static_cast<uint32_t>(data_size));
    for (size_t i = 0; i < data_size; ++i) b.put<uint8_t>(static_cast<uint8_t>(i));
    b.put<uint32_t>(2).put<uint32_t>(2).put<int8_t>(1).put<int8_t>(-2).put<uint32_t>(0);
    return cdr::decode(type_, b.bytes());
  }

  cdr::Schema schema_;
  const cdr::StructType& type_;
};

}  // namespace

TEST_F(CdrPrinterTest, PrintsYamlLikeBlocks) {
  EXPECT_EQ(cdr::to_yaml(sample()),
            "header:\n"
            "  stamp_ns: 42\n"
            "  frame_id: \"map\"\n"
            "  seq: 7\n"
            "mode: MODE_ON\n"
            "ok: true\n"
            "letter: 'x'\n"
            "ratio: 0.1\n"
            "names: [\"a\", \"b \\\"q\\\"\"]\n"
            "poses:\n"
            "  - x: 0.0\n"
            "    y: 0.0\n"
            "    theta: 0.0\n"
            "  - x: 1.0\n"
            "    y: -1.0\n"
            "    theta: 0.5\n"
            "  - x: 2.0\n"
            "    y: -2.0\n"
            "    theta: 1.0\n"
            "covariance: [1.0, 2.0, 3.0, 4.0]\n"
            "data: [0, 1, 2]\n"
            "rows:\n"
            "  - [1, -2]\n"
            "  - []\n");
}

TEST_F(CdrPrinterTest, AbbreviatesLongLists) {
  std::string yaml = cdr::to_yaml(sample(921600));
  EXPECT_NE(yaml.find("data: [0, 1, 2, 3, 4, 5, 6, 7, ... (921600 items)]\n"), std::string::npos) << yaml;

  cdr::PrintOptions two{2, true};
  yaml = cdr::to_yaml(sample(), two);
  EXPECT_NE(yaml.find("covariance: [1.0, 2.0, ... (4 items)]\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("    theta: 0.5\n  ... (3 items)\n"), std::string::npos) << yaml;  // block lists too

  cdr::PrintOptions all{0, true};
  yaml = cdr::to_yaml(sample(20), all);
  EXPECT_NE(yaml.find("data: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19]\n"),
            std::string::npos)
      << yaml;
}

TEST_F(CdrPrinterTest, NoArraysShowsOnlyTypeAndLength) {
  cdr::PrintOptions no_arrays{8, false};
  std::string yaml = cdr::to_yaml(sample(921600), no_arrays);
  EXPECT_NE(yaml.find("data: <sequence<uint8>, length 921600>\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("covariance: <double[4]>\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("poses: <sequence<demo::Pose2D>, length 3>\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("  frame_id: \"map\"\n"), std::string::npos) << yaml;  // scalars stay
}

TEST_F(CdrPrinterTest, SelectsFieldPaths) {
  cdr::Value v = sample();
  EXPECT_EQ(cdr::to_yaml(v.select("header.stamp_ns")), "42\n");
  EXPECT_EQ(cdr::to_yaml(v.select("header")), "stamp_ns: 42\nframe_id: \"map\"\nseq: 7\n");
  EXPECT_EQ(cdr::to_yaml(v.select("poses[1].y")), "-1.0\n");
  EXPECT_EQ(cdr::to_yaml(v.select("poses[2]")), "x: 2.0\ny: -2.0\ntheta: 1.0\n");
  EXPECT_EQ(cdr::to_yaml(v.select("data[2]")), "2\n");
  EXPECT_EQ(cdr::to_yaml(v.select("rows[0][1]")), "-2\n");
  EXPECT_EQ(cdr::to_yaml(v.select("names")), "[\"a\", \"b \\\"q\\\"\"]\n");
  EXPECT_EQ(cdr::to_yaml(v.select("mode")), "MODE_ON\n");
}

TEST_F(CdrPrinterTest, PathErrorsSayWhatExists) {
  cdr::Value v = sample();
  try {
    v.select("header.stamp");
    FAIL();
  } catch (const cdr::PathError& e) {
    EXPECT_STREQ(e.what(), "no member 'stamp' in demo::Header (members: stamp_ns, frame_id, seq)");
  }
  EXPECT_THROW(v.select("poses[3]"), cdr::PathError);
  EXPECT_THROW(v.select("header[0]"), cdr::PathError);
  EXPECT_THROW(v.select("ok.x"), cdr::PathError);
  EXPECT_THROW(v.select("poses[x]"), cdr::PathError);
  EXPECT_THROW(v.select(""), cdr::PathError);

  // The same checks on the types alone (echo --field before any sample arrives).
  EXPECT_EQ(cdr::resolve_path(type_, "poses[5].theta").describe(), "double");
  EXPECT_EQ(cdr::resolve_path(type_, "covariance[3]").describe(), "double");
  EXPECT_THROW(cdr::resolve_path(type_, "covariance[4]"), cdr::PathError);
  EXPECT_THROW(cdr::resolve_path(type_, "header.nope"), cdr::PathError);
}

TEST_F(CdrPrinterTest, FormatsFloatsReadably) {
  auto schema = cdr::Schema::parse("struct F { float f; double d; double nan; double inf; double tiny; };");
  CdrBuilder b(true);
  b.put<float>(0.1f).put<double>(3.0).put<double>(std::numeric_limits<double>::quiet_NaN());
  b.put<double>(-std::numeric_limits<double>::infinity()).put<double>(1e-300);
  EXPECT_EQ(cdr::to_yaml(cdr::decode(schema.get_struct("F"), b.bytes())),
            "f: 0.1\nd: 3.0\nnan: .nan\ninf: -.inf\ntiny: 1e-300\n");
}

TEST_F(CdrPrinterTest, EscapesControlCharactersInStrings) {
  auto schema = cdr::Schema::parse("struct S { string s; };");
  CdrBuilder b(true);
  b.string(std::string("tab\there\nbell\x07", 14));
  EXPECT_EQ(cdr::to_yaml(cdr::decode(schema.get_struct("S"), b.bytes())), "s: \"tab\\there\\nbell\\x07\"\n");
}

// The IDL subset parser of humanav_cdr: every schema of idl/ and the constructs it must handle.
#include <humanav/cdr/schema.hpp>
#include <humanav/msg/types.hpp>

#include <gtest/gtest.h>

namespace cdr = humanav::cdr;
namespace msg = humanav::msg;

namespace {

constexpr const char* kConstructs = R"idl(// line comment
/* block comment
   over two lines */
#define NOT_SEEN 1
module outer {
  typedef sequence<double> Doubles;
  module inner {
    enum Color { RED, @value(5) GREEN, BLUE, };
    struct Point { double x, y; };
    @final
    struct Shape {
      @key uint32 id;
      unsigned long long big;
      long long neg;
      short s;
      unsigned short us;
      long l;
      ::outer::inner::Point corners[2][3];
      sequence<Point, 4> points;
      sequence<sequence<int8> > nested;
      string<8> label;
      Doubles weights;
      Color color;
      @unit("m") float height;
      char c; octet o; boolean b;
    };
  };
};
)idl";

std::string describe_member(const cdr::StructType& st, const char* name) {
  const cdr::Member* m = st.find(name);
  return m ? m->type->describe() : "<missing>";
}

}  // namespace

TEST(CdrSchema, ParsesTheSchemaOfEveryIdlType) {
  ASSERT_GE(msg::all_types().size(), 30u);
  for (const auto& type : msg::all_types()) {
    SCOPED_TRACE(std::string(type.name));
    cdr::Schema schema = cdr::Schema::parse(type.schema);
    const cdr::StructType* st = schema.find_struct(type.name);
    ASSERT_NE(st, nullptr);
    EXPECT_FALSE(st->members.empty());
  }
}

TEST(CdrSchema, KnowsTheMembersOfImage) {
  auto schema = cdr::Schema::parse(msg::TypeSupport<humanav_msg_Image>::schema());
  const auto& image = schema.get_struct("humanav::msg::Image");
  EXPECT_EQ(image.member_names(), "header, height, width, encoding, step, data");
  EXPECT_EQ(describe_member(image, "header"), "humanav::msg::Header");
  EXPECT_EQ(describe_member(image, "data"), "sequence<uint8>");
  EXPECT_EQ(&schema.get_struct("::humanav::msg::Image"), &image);  // a leading :: is allowed
}

TEST(CdrSchema, RemembersKeysOnly) {
  auto schema = cdr::Schema::parse(msg::TypeSupport<humanav_msg_Health>::schema());
  const auto& health = schema.get_struct("humanav::msg::Health");
  EXPECT_TRUE(health.find("component")->key);
  EXPECT_FALSE(health.find("host")->key);
}

TEST(CdrSchema, HandlesTheConstructsOfTheSubset) {
  auto schema = cdr::Schema::parse(kConstructs);
  const auto& shape = schema.get_struct("outer::inner::Shape");
  EXPECT_TRUE(shape.find("id")->key);
  EXPECT_EQ(describe_member(shape, "id"), "uint32");
  EXPECT_EQ(describe_member(shape, "big"), "uint64");
  EXPECT_EQ(describe_member(shape, "neg"), "int64");
  EXPECT_EQ(describe_member(shape, "s"), "int16");
  EXPECT_EQ(describe_member(shape, "us"), "uint16");
  EXPECT_EQ(describe_member(shape, "l"), "int32");
  EXPECT_EQ(describe_member(shape, "corners"), "outer::inner::Point[2][3]");
  EXPECT_EQ(describe_member(shape, "points"), "sequence<outer::inner::Point, 4>");
  EXPECT_EQ(describe_member(shape, "nested"), "sequence<sequence<int8>>");
  EXPECT_EQ(describe_member(shape, "label"), "string<8>");
  EXPECT_EQ(describe_member(shape, "weights"), "sequence<double>");  // typedef in the outer module
  EXPECT_EQ(describe_member(shape, "color"), "outer::inner::Color");
  EXPECT_EQ(describe_member(shape, "height"), "float");
  EXPECT_EQ(describe_member(shape, "o"), "uint8");
  EXPECT_EQ(describe_member(shape, "b"), "boolean");

  const auto& point = schema.get_struct("outer::inner::Point");
  EXPECT_EQ(point.member_names(), "x, y");  // two declarators in one member declaration

  const cdr::EnumType& color = *shape.find("color")->type->enumeration;
  ASSERT_EQ(color.enumerators.size(), 3u);
  EXPECT_EQ(color.find(0)->name, "RED");
  EXPECT_EQ(color.find(5)->name, "GREEN");  // @value
  EXPECT_EQ(color.find(6)->name, "BLUE");   // continues after @value
  EXPECT_EQ(color.find(1), nullptr);
}

TEST(CdrSchema, ReportsUnknownTypesWithTheirLine) {
  try {
    cdr::Schema::parse("module m {\nstruct A {\n  Missing x;\n};\n};\n");
    FAIL() << "expected a SchemaError";
  } catch (const cdr::SchemaError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("unknown type 'Missing'"), std::string::npos) << e.what();
  }
}

TEST(CdrSchema, ReportsSyntaxErrorsWithTheirLine) {
  try {
    cdr::Schema::parse("struct A {\n  uint32 x\n};\n");
    FAIL() << "expected a SchemaError";
  } catch (const cdr::SchemaError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("expected ';'"), std::string::npos) << e.what();
  }
}

TEST(CdrSchema, RejectsWhatTheDecoderCannotHandle) {
  EXPECT_THROW(cdr::Schema::parse("union U switch (long) { case 1: long a; };"), cdr::SchemaError);
  EXPECT_THROW(cdr::Schema::parse("struct A { wstring w; };"), cdr::SchemaError);
  EXPECT_THROW(cdr::Schema::parse("struct A { long double d; };"), cdr::SchemaError);
  EXPECT_THROW(cdr::Schema::parse("struct B {}; struct A : B { long x; };"), cdr::SchemaError);
  EXPECT_THROW(cdr::Schema::parse("struct A { long x; }; struct A { long y; };"), cdr::SchemaError);
  EXPECT_THROW(cdr::Schema::parse("struct A { long x; "), cdr::SchemaError);
}

TEST(CdrSchema, GetStructNamesTheStructsThatExist) {
  auto schema = cdr::Schema::parse("module m { struct A { long x; }; struct B { long y; }; };");
  EXPECT_EQ(schema.struct_names(), (std::vector<std::string>{"m::A", "m::B"}));
  try {
    schema.get_struct("m::C");
    FAIL();
  } catch (const cdr::SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("m::A, m::B"), std::string::npos) << e.what();
  }
}

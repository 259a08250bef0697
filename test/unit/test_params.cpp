#include <humanav/runtime/params.hpp>

#include <gtest/gtest.h>

using humanav::runtime::ParamError;
using humanav::runtime::Params;

namespace {

std::string error_key(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const ParamError& e) {
    return e.key();
  }
  return "<no error>";
}

}  // namespace

TEST(Params, DefaultsAndValues) {
  auto p = Params::from_text("rate_hz: 15\nname: cam\nflags: [1, 2.5]\ncamera:\n  fx: 544.5\n");
  EXPECT_DOUBLE_EQ(p.get("rate_hz", 30.0), 15.0);
  EXPECT_EQ(p.get<std::string>("name", "x"), "cam");
  EXPECT_EQ(p.get<std::vector<double>>("flags", {}), (std::vector<double>{1, 2.5}));
  EXPECT_DOUBLE_EQ(p.get("camera.fx", 0.0), 544.5);
  EXPECT_EQ(p.get("absent", 7), 7);
  EXPECT_NO_THROW(p.check_all_used());
}

TEST(Params, UnknownKeyIsNamed) {
  auto p = Params::from_text("rate_hz: 15\ncamera:\n  fx: 1\n  fz: 2\n");
  p.get("rate_hz", 30.0);
  p.get("camera.fx", 0.0);
  EXPECT_EQ(error_key([&] { p.check_all_used(); }), "camera.fz");
}

TEST(Params, IllTypedValueIsNamed) {
  auto p = Params::from_text("rate_hz: fast\ncount: 2.5\nenabled: maybe\nwidth: -3\n");
  EXPECT_EQ(error_key([&] { p.get("rate_hz", 30.0); }), "rate_hz");
  EXPECT_EQ(error_key([&] { p.get("count", 1); }), "count");
  EXPECT_EQ(error_key([&] { p.get("enabled", true); }), "enabled");
  EXPECT_EQ(error_key([&] { p.get<uint32_t>("width", 640); }), "width");
}

TEST(Params, RangeAndChoices) {
  auto p = Params::from_text("rate_hz: 5000\nmode: fast\n");
  EXPECT_EQ(error_key([&] { p.get_in_range("rate_hz", 30.0, 0.1, 1000.0); }), "rate_hz");
  EXPECT_EQ(error_key([&] { p.get_choice("mode", "slow", {"slow", "exact"}); }), "mode");
}

TEST(Params, RequiredAndOverrides) {
  Params p;
  EXPECT_EQ(error_key([&] { p.require<std::string>("map_file"); }), "map_file");
  p.set("map_file", "lab.bt");
  p.set("camera.fx", "550");
  EXPECT_EQ(p.require<std::string>("map_file"), "lab.bt");
  EXPECT_DOUBLE_EQ(p.get("camera.fx", 0.0), 550.0);
}

TEST(Params, MalformedYamlIsAnError) {
  EXPECT_THROW(Params::from_text("rate_hz: [1, 2\n"), ParamError);
  EXPECT_THROW(Params::from_text("- just\n- a list\n"), ParamError);
  EXPECT_THROW(Params::from_file("/no/such/params.yaml"), ParamError);
}

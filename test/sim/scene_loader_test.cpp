// Scene files: errors name the file and line; the shipped worlds load and have the geometry their
// scenarios need; scripted motion follows its waypoints.

#include <humanav/sim/mesh.hpp>
#include <humanav/sim/scene.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

using namespace humanav::sim;
namespace fs = std::filesystem;

/// Expects parse_scene to fail at `line` with a message containing `words`.
void expect_error(const std::string& yaml, int line, const std::string& words) {
  try {
    parse_scene(yaml, "test_scene.yaml");
    FAIL() << "no error for:\n" << yaml;
  } catch (const SceneError& e) {
    EXPECT_EQ(e.file(), "test_scene.yaml");
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_NE(std::string(e.what()).find("test_scene.yaml:" + std::to_string(line) + ":"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

fs::path temp_dir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("humanav_scene_test_" + name);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(SceneErrors, UnknownKeyNamesFileAndLine) {
  expect_error(R"(name: t
objects:
  - type: box
    size: [1, 1, 1]
    colour: red
)", 5, "unknown key 'colour'");
  expect_error("name: t\nlights: {}\n", 2, "unknown key 'lights'");
  // A key of another object type is unknown for this one.
  expect_error("objects:\n  - {type: box, size: [1, 1, 1], steps: 3}\n", 2, "unknown key 'steps'");
}

TEST(SceneErrors, UnknownMaterialNamesTheObjectsLine) {
  expect_error(R"(materials:
  wood: {kind: wood}
objects:
  - {name: a, type: box, size: [1, 1, 1], material: wood}
  - {name: b, type: box, size: [1, 1, 1], material: marble}
)", 5, "unknown material 'marble'");
  expect_error("materials:\n  m: {kind: velvet}\n", 2, "unknown material kind 'velvet'");
}

TEST(SceneErrors, MissingTextureNamesTheImageLine) {
  expect_error(R"(materials:
  poster:
    kind: image
    image: textures/does_not_exist.png
)", 4, "texture 'textures/does_not_exist.png' not found");
}

TEST(SceneErrors, WrongTypesAndValues) {
  expect_error("objects:\n  - {type: box, size: [1, 1]}\n", 2, "list of 3 numbers");
  expect_error("objects:\n  - {type: sphere, radius: big}\n", 2, "'radius' must be a number");
  expect_error("objects:\n  - {type: sphere, radius: -1}\n", 2, "must be positive");
  expect_error("objects:\n  - {type: pyramid}\n", 2, "unknown object type 'pyramid'");
  expect_error("objects:\n  - type: sphere\n    radius: 0.1\n    motion: {kind: roll, waypoints: [[0, 0, 0]]}\n", 4, "at least 2");
  expect_error("objects:\n  - type: sphere\n    radius: 0.1\n    static: true\n    motion: {kind: roll, waypoints: [[0, 0, 0], [1, 0, 0]]}\n", 4,
               "cannot be static");
  expect_error("robot: {fixed_base: true}\n", 1, "fixed_base_height");
  expect_error("objects: [\n", 2, "YAML syntax");
  expect_error("objects:\n  - {name: a, type: box, size: [1, 1, 1]}\n  - {name: a, type: box, size: [1, 1, 1]}\n", 3, "used twice");
}

TEST(SceneErrors, ErrorsInABaseSceneNameTheBaseFile) {
  fs::path dir = temp_dir("extends");
  write(dir / "base.yaml", "objects:\n  - {type: box, size: [1, 1, 1], material: nope}\n");
  write(dir / "derived.yaml", "extends: base.yaml\n");
  try {
    load_scene((dir / "derived.yaml").string());
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(fs::path(e.file()).filename(), "base.yaml");
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_THROW(load_scene((dir / "missing.yaml").string()), SceneError);
}

TEST(SceneParsing, ReadsEveryField) {
  const Scene s = parse_scene(R"(name: all
bounds: {min: [-1, -2, -0.5], max: [3, 4, 2]}
background: [0.1, 0.2, 0.3]
light: {direction: [0, 0, -2], intensity: 0.5, ambient: 0.25}
robot: {x: 1, y: 2, theta_deg: 90}
materials:
  floor: {kind: tiles, color: [0.5, 0.5, 0.5], color2: [0.1, 0.1, 0.1], scale: 0.3, contrast: 0.1}
objects:
  - {name: ground, type: plane, size: [4, 6], material: floor, walkable: true}
  - {name: step, type: stairs, steps: 3, step_height: 0.05, step_depth: 0.3, width: 1, pose: {xyz: [1, 0, 0], yaw_deg: 90}}
  - {name: can, type: cylinder, radius: 0.1, height: 0.3, static: false}
  - name: walker
    type: person
    motion: {kind: walk, waypoints: [[0, 0, 0], [2, 0, 0]], speed: 0.5, start_time: 1, loop: true}
)", "all.yaml");
  EXPECT_EQ(s.name, "all");
  EXPECT_EQ(s.bounds_min, Eigen::Vector3d(-1, -2, -0.5));
  EXPECT_NEAR(s.light.direction.z(), -1.0, 1e-12);
  EXPECT_NEAR(s.robot.pose.theta, M_PI / 2, 1e-12);
  ASSERT_EQ(s.objects.size(), 4u);
  EXPECT_EQ(s.objects[0].id, 1);
  EXPECT_TRUE(s.objects[0].walkable);
  EXPECT_EQ(s.objects[1].steps, 3);
  EXPECT_TRUE(s.objects[1].size.isApprox(Eigen::Vector3d(0.9, 1, 0.15)));
  EXPECT_EQ(s.objects[1].material, "default");   // the built-in grey
  EXPECT_NO_THROW(s.material("default"));
  EXPECT_FALSE(s.objects[2].is_static);
  EXPECT_FALSE(s.objects[3].is_static);
  ASSERT_TRUE(s.objects[3].motion);
  EXPECT_TRUE(s.objects[3].motion->loop);
  EXPECT_EQ(s.objects[3].line, 12);
}

TEST(SceneMotion, WalkFollowsWaypointsAndFacesItsWay) {
  const Scene s = parse_scene(R"(objects:
  - name: walker
    type: person
    motion: {kind: walk, waypoints: [[0, 0, 0], [2, 0, 0], [2, 2, 0]], speed: 0.5, start_time: 1}
)", "walk.yaml");
  const SceneObject& o = s.object("walker");
  EXPECT_TRUE(s.object_pose(o, 0.0).translation().isApprox(Eigen::Vector3d(0, 0, 0)));     // waits until start_time
  EXPECT_TRUE(s.object_pose(o, 3.0).translation().isApprox(Eigen::Vector3d(1, 0, 0)));     // 0.5 m/s for 2 s
  EXPECT_TRUE(s.object_pose(o, 7.0).translation().isApprox(Eigen::Vector3d(2, 1, 0)));     // turned the corner
  EXPECT_NEAR(humanav::geometry::yaw_of(s.object_pose(o, 7.0)), M_PI / 2, 1e-9);          // facing +y now
  EXPECT_TRUE(s.object_pose(o, 100.0).translation().isApprox(Eigen::Vector3d(2, 2, 0)));   // stops at the end
}

TEST(SceneMotion, LoopingRollSpinsLikeABall) {
  const Scene s = parse_scene(R"(objects:
  - name: ball
    type: sphere
    radius: 0.1
    motion: {kind: roll, waypoints: [[0, 0, 0.1], [1, 0, 0.1]], speed: 0.25, loop: true}
)", "roll.yaml");
  const SceneObject& o = s.object("ball");
  const auto p = s.object_pose(o, 2.0);   // 0.5 m along +x
  EXPECT_TRUE(p.translation().isApprox(Eigen::Vector3d(0.5, 0, 0.1)));
  // 0.5 m / 0.1 m radius = 5 rad about z x direction = +y.
  EXPECT_TRUE(p.linear().isApprox(Eigen::AngleAxisd(5.0, Eigen::Vector3d::UnitY()).toRotationMatrix(), 1e-9));
  EXPECT_TRUE(s.object_pose(o, 8.0 + 2.0).translation().isApprox(p.translation()));   // a lap is 2 m = 8 s
}

TEST(ShippedWorlds, AllLoadAndHaveAStart) {
  for (const char* name : {"two_level", "two_level_cluttered", "clutter_course", "calibration_stage"}) {
    SCOPED_TRACE(name);
    const Scene s = load_scene(world_path(name));
    EXPECT_EQ(s.name, name);
    EXPECT_FALSE(s.objects.empty());
    EXPECT_TRUE((s.bounds_min.head<2>().array() < Eigen::Array2d(s.robot.pose.x, s.robot.pose.y)).all());
    EXPECT_TRUE((s.bounds_max.head<2>().array() > Eigen::Array2d(s.robot.pose.x, s.robot.pose.y)).all());
  }
  EXPECT_TRUE(load_scene(world_path("calibration_stage")).robot.fixed_base);
}

TEST(ShippedWorlds, TwoLevelRampIsGentleAndClutterIsUnmapped) {
  const Scene base = load_scene(world_path("two_level"));
  const SceneObject& ramp = base.object("ramp");
  EXPECT_LE(std::atan2(ramp.size.z(), ramp.size.x()) * 180 / M_PI, 6.0);
  EXPECT_GE(base.object("upper_level").size.z(), 0.2);
  for (const auto& o : base.objects) EXPECT_TRUE(o.is_static) << o.name;

  const Scene cluttered = load_scene(world_path("two_level_cluttered"));
  EXPECT_GT(cluttered.objects.size(), base.objects.size());
  int moving = 0, unmapped = 0;
  for (const auto& o : cluttered.objects) {
    moving += o.motion.has_value();
    unmapped += !o.is_static;
  }
  EXPECT_EQ(moving, 2);   // the person and the rolling ball
  EXPECT_GE(unmapped, 10);
  EXPECT_EQ(cluttered.object("person").type, SceneObject::Type::person);
}

/// Free width between two boxes that face each other across y = centre_y, at height z.
double gap_at(const Scene& s, const std::string& left, const std::string& right, double z) {
  auto extent = [&](const std::string& name) {
    const SceneObject& o = s.object(name);
    EXPECT_LE(o.pose.translation().z(), z);
    EXPECT_GE(o.pose.translation().z() + o.size.z(), z);
    return std::pair{o.pose.translation().y() - 0.5 * o.size.y(), o.pose.translation().y() + 0.5 * o.size.y()};
  };
  return extent(left).first - extent(right).second;
}

TEST(ShippedWorlds, ClutterCourseHasTheThesisObstacles) {
  const Scene s = load_scene(world_path("clutter_course"));
  const SceneObject& bar = s.object("bar");
  EXPECT_NEAR(bar.size.z(), 0.06, 1e-9);
  EXPECT_NEAR(bar.size.x(), 0.04, 1e-9);
  for (const char* name : {"steps_up", "steps_down"}) {
    const SceneObject& st = s.object(name);
    EXPECT_EQ(st.steps, 2);
    EXPECT_NEAR(st.step_height, 0.05, 1e-9);
    EXPECT_TRUE(st.walkable);
  }
  EXPECT_NEAR(gap_at(s, "passage_arm_left", "passage_arm_right", 0.3), 0.30, 1e-6);   // the walking arms (~0.37 m) touch facing forward
  EXPECT_NEAR(gap_at(s, "passage_foot_left", "passage_foot_right", 0.05), 0.35, 1e-6);
}

TEST(Solids, ContainmentMatchesTheDocumentedOrigins) {
  const Scene s = parse_scene(R"(objects:
  - {name: box, type: box, size: [1, 2, 3], pose: {xyz: [10, 0, 0]}}
  - {name: stairs, type: stairs, steps: 2, step_height: 0.1, step_depth: 0.3, width: 1}
  - {name: ramp, type: ramp, size: [2, 1, 0.2]}
)", "solids.yaml");
  auto inside = [&](const std::string& name, Eigen::Vector3d world) {
    const SceneObject& o = s.object(name);
    for (const auto& solid : solids_of(o))
      if (solid.contains(o.pose.inverse() * world)) return true;
    return false;
  };
  EXPECT_TRUE(inside("box", {10.4, 0.9, 2.9}));   // origin at the bottom face's centre
  EXPECT_FALSE(inside("box", {10.4, 0.9, -0.1}));
  EXPECT_TRUE(inside("stairs", {0.15, 0, 0.09}));  // first tread
  EXPECT_FALSE(inside("stairs", {0.15, 0, 0.11}));
  EXPECT_TRUE(inside("stairs", {0.45, 0, 0.19}));  // second tread
  EXPECT_TRUE(inside("ramp", {1.0, 0, 0.09}));     // halfway up: 0.1 m
  EXPECT_FALSE(inside("ramp", {1.0, 0, 0.11}));
}

}  // namespace

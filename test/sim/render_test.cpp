// Renderer against analytic geometry: depth of a plane and a box to < 1 mm, labels, incidence,
// distortion consistent with camera::CameraModel, moving objects, the robot, shadows, top view,
// and the materials' determinism.

#include <humanav/camera/camera_model.hpp>
#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/materials.hpp>
#include <humanav/sim/mesh.hpp>
#include <humanav/sim/renderer.hpp>
#include <humanav/sim/scene.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace {

using namespace humanav;
using namespace humanav::sim;
using geometry::Pose3;
using Eigen::Vector2d;
using Eigen::Vector3d;

const char* kPlaneAndBox = R"(name: plane_and_box
light: {direction: [0, 1, -1], intensity: 0.6, ambient: 0.3}
materials:
  grey: {kind: solid, color: [0.5, 0.5, 0.5]}
  tiles: {kind: checker, color: [0.8, 0.8, 0.8], color2: [0.3, 0.3, 0.3], scale: 0.25}
objects:
  - {name: ground, type: plane, size: [40, 40], material: tiles, walkable: true}
  - {name: block, type: box, size: [0.4, 0.6, 0.5], pose: {xyz: [2.0, 0.3, 0.0], yaw_deg: 20}, material: grey}
)";

/// A camera at `position` looking along +x, pitched down by `pitch` (rad).
Pose3 camera_looking_forward(const Vector3d& position, double pitch) {
  return geometry::pose_from_xyz_rpy(position.x(), position.y(), position.z(), 0, pitch, 0) * camera::optical_from_link();
}

/// Distance along a unit ray to a box given by its pose (bottom face centre) and size, or inf.
double ray_box(const Vector3d& o, const Vector3d& d, const Pose3& pose, const Vector3d& size) {
  const Vector3d lo(-0.5 * size.x(), -0.5 * size.y(), 0), hi(0.5 * size.x(), 0.5 * size.y(), size.z());
  const Vector3d ol = pose.inverse() * o, dl = pose.linear().transpose() * d;
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    double a = (lo[k] - ol[k]) / dl[k], b = (hi[k] - ol[k]) / dl[k];
    t0 = std::max(t0, std::min(a, b));
    t1 = std::min(t1, std::max(a, b));
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

TEST(Render, DepthLabelsAndIncidenceMatchTheAnalyticScene) {
  const Scene scene = parse_scene(kPlaneAndBox, "plane_and_box.yaml");
  Renderer renderer(scene);
  camera::Intrinsics k = camera::Intrinsics::from_fov(320, 240, 60.9 * M_PI / 180, 47.6 * M_PI / 180, -0.05);
  const camera::CameraModel model(k);
  const Pose3 world_from_optical = camera_looking_forward({0, 0, 0.5}, 15 * M_PI / 180);
  const RenderImages img = renderer.render(CameraRays::of(model), world_from_optical);

  // Expected label and depth of every pixel, from the same unprojection the algorithms use.
  const SceneObject& block = scene.object("block");
  cv::Mat expected_label(k.height, k.width, CV_16UC1), expected_depth(k.height, k.width, CV_64F), expected_cos(k.height, k.width, CV_64F);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const Vector3d d_opt = model.unproject(Vector2d(u, v));
      const Vector3d o = world_from_optical.translation(), d = world_from_optical.linear() * d_opt;
      const double t_plane = d.z() < 0 ? -o.z() / d.z() : std::numeric_limits<double>::infinity();
      const bool on_plane = std::isfinite(t_plane) && (o + t_plane * d).head<2>().cwiseAbs().maxCoeff() <= 20;
      const double t_box = ray_box(o, d, block.pose, block.size);
      uint16_t label = 0;
      double t = std::numeric_limits<double>::quiet_NaN(), cosine = 0;
      if (t_box < (on_plane ? t_plane : std::numeric_limits<double>::infinity())) {
        label = make_label(SurfaceClass::obstacle, block.id), t = t_box;
      } else if (on_plane) {
        label = make_label(SurfaceClass::floor, scene.object("ground").id), t = t_plane, cosine = -d.z();
      }
      expected_label.at<uint16_t>(v, u) = label;
      expected_depth.at<double>(v, u) = t * d_opt.z();
      expected_cos.at<double>(v, u) = cosine;
    }

  int compared = 0, floor_pixels = 0, box_pixels = 0, background = 0;
  double worst = 0;
  for (int v = 1; v + 1 < k.height; ++v)
    for (int u = 1; u + 1 < k.width; ++u) {
      const uint16_t label = expected_label.at<uint16_t>(v, u);
      bool interior = true;   // away from silhouette edges, where a pixel may go either way
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) interior &= expected_label.at<uint16_t>(v + dv, u + du) == label;
      if (!interior) continue;
      ++compared;
      ASSERT_EQ(img.labels.at<uint16_t>(v, u), label) << "pixel " << u << ", " << v;
      if (label == 0) {
        EXPECT_TRUE(std::isnan(img.depth.at<float>(v, u)));
        ++background;
        continue;
      }
      const double depth = expected_depth.at<double>(v, u);
      if (depth > 10) continue;   // far floor: compared for labels only
      worst = std::max(worst, std::abs(img.depth.at<float>(v, u) - depth));
      (label_class(label) == SurfaceClass::floor ? floor_pixels : box_pixels)++;
      if (label_class(label) == SurfaceClass::floor) {
        EXPECT_NEAR(img.incidence.at<float>(v, u), expected_cos.at<double>(v, u), 1e-4);
        EXPECT_NEAR(img.normals.at<cv::Vec3f>(v, u)[2], 1.0f, 1e-5f);
      }
    }
  EXPECT_LT(worst, 1e-3) << "largest depth error (m)";
  EXPECT_GT(floor_pixels, 10000);
  EXPECT_GT(box_pixels, 2000);
  EXPECT_GT(background, 1000);
  EXPECT_GT(compared, 0.9 * k.width * k.height);
}

TEST(Render, DistortionMatchesTheCameraModel) {
  // Small spheres across the image, strongest distortion in the corners: each must be drawn
  // where CameraModel::project puts its centre.
  camera::Intrinsics k{640, 480, 550.0, 545.0, 315.0, 236.0, -0.08};
  const camera::CameraModel model(k);
  const Pose3 world_from_optical = camera_looking_forward({0, 0, 1.0}, 0.0);
  std::ostringstream yaml;
  yaml << "materials: {white: {kind: solid, color: [0.9, 0.9, 0.9]}}\nobjects:\n";
  std::vector<Vector3d> centres_optical;
  for (double y : {-0.38, 0.0, 0.38})
    for (double x : {-0.52, -0.25, 0.0, 0.25, 0.52}) {
      const Vector3d p = 1.5 * Vector3d(x, y, 1).normalized();
      const Vector3d w = world_from_optical * p;
      centres_optical.push_back(p);
      yaml << "  - {type: sphere, radius: 0.02, material: white, pose: {xyz: [" << w.x() << ", " << w.y() << ", " << w.z() << "]}}\n";
    }
  const Scene scene = parse_scene(yaml.str(), "spheres.yaml");
  Renderer renderer(scene);
  const RenderImages img = renderer.render(CameraRays::of(model), world_from_optical, kLabels);

  std::map<int, Eigen::Vector3d> sums;   // id -> (sum u, sum v, count)
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
      if (int id = label_id(img.labels.at<uint16_t>(v, u)))  // Eigen vectors start uninitialised
        sums.try_emplace(id, Vector3d::Zero()).first->second += Vector3d(u, v, 1);
  ASSERT_EQ(sums.size(), centres_optical.size());
  double worst = 0, largest_distortion = 0;
  for (size_t i = 0; i < centres_optical.size(); ++i) {
    const Vector3d& s = sums[static_cast<int>(i) + 1];
    const Vector2d drawn = s.head<2>() / s.z();
    const Vector2d projected = *model.project(centres_optical[i]);
    const Vector2d pinhole(k.fx * centres_optical[i].x() / centres_optical[i].z() + k.cx, k.fy * centres_optical[i].y() / centres_optical[i].z() + k.cy);
    worst = std::max(worst, (drawn - projected).norm());
    largest_distortion = std::max(largest_distortion, (pinhole - projected).norm());
  }
  EXPECT_LT(worst, 0.3) << "px between drawn and projected sphere centres";
  EXPECT_GT(largest_distortion, 10.0) << "the test would not notice missing distortion";
}

TEST(Render, ScriptedObjectsMove) {
  const Scene scene = parse_scene(R"(objects:
  - {name: ground, type: plane, size: [10, 10], walkable: true}
  - name: ball
    type: sphere
    radius: 0.1
    motion: {kind: roll, waypoints: [[1, -0.5, 0.1], [1, 0.5, 0.1]], speed: 0.5}
  - name: walker
    type: person
    motion: {kind: walk, waypoints: [[3, -1, 0], [3, 1, 0]], speed: 1.0}
)", "moving.yaml");
  Renderer renderer(scene);
  const uint16_t ball = make_label(SurfaceClass::obstacle, scene.object("ball").id);
  auto down_at = [&](double x, double y) { return renderer.cast(Vector3d(x, y, 1.0), -Vector3d::UnitZ()); };
  ASSERT_TRUE(down_at(1, -0.5));
  EXPECT_EQ(down_at(1, -0.5)->label, ball);
  EXPECT_NEAR(down_at(1, -0.5)->distance, 0.8, 2.5e-3);   // 32 x 16 facets: within 2 mm of the sphere
  EXPECT_EQ(label_class(down_at(1, 0.0)->label), SurfaceClass::floor);
  renderer.set_time(1.0);   // 0.5 m further
  EXPECT_EQ(label_class(down_at(1, -0.5)->label), SurfaceClass::floor);
  EXPECT_EQ(down_at(1, 0.0)->label, ball);
  EXPECT_NEAR(down_at(1, 0.0)->distance, 0.8, 2.5e-3);
  // The person's head passes from y = -1 to y = +1 (height 1.75 m).
  auto from_above = [&](double y) { return renderer.cast(Vector3d(3, y, 3.0), -Vector3d::UnitZ())->distance; };
  renderer.set_time(0.0);
  EXPECT_NEAR(from_above(-1), 3.0 - 1.75, 0.01);
  EXPECT_NEAR(from_above(1), 3.0, 1e-4);
  renderer.set_time(2.0);
  EXPECT_NEAR(from_above(1), 3.0 - 1.75, 0.01);
}

TEST(Render, ShadowsDarkenWhatTheBoxHidesFromTheLight) {
  const Scene scene = parse_scene(kPlaneAndBox, "plane_and_box.yaml");
  const camera::CameraModel model(camera::Intrinsics::from_fov(320, 240, 1.06, 0.83));
  const Pose3 world_from_optical = camera_looking_forward({0, 0, 0.5}, 15 * M_PI / 180);
  // The light travels along (0, 1, -1): the ground at (2, 0.7) sees it only through the box.
  const Vector2d pixel = *model.project(world_from_optical.inverse() * Vector3d(2.0, 0.7, 0.0));
  const int u = static_cast<int>(std::lround(pixel.x())), v = static_cast<int>(std::lround(pixel.y()));
  Renderer lit(scene), shadowed(scene, RendererOptions{true});
  const RenderImages a = lit.render(CameraRays::of(model), world_from_optical), b = shadowed.render(CameraRays::of(model), world_from_optical);
  ASSERT_EQ(label_class(a.labels.at<uint16_t>(v, u)), SurfaceClass::floor);
  const cv::Vec3b bright = a.rgb.at<cv::Vec3b>(v, u), dark = b.rgb.at<cv::Vec3b>(v, u);
  EXPECT_LT(dark[1], 0.85 * bright[1]);
}

TEST(Render, TopViewShowsTheBoxFromAbove) {
  const Scene scene = parse_scene(kPlaneAndBox, "plane_and_box.yaml");
  Renderer renderer(scene);
  const RenderImages top = renderer.render_top_view({0, -1}, {4, 1}, 0.01, 2.0, kColor | kLabels | kDepth);
  ASSERT_EQ(top.rgb.cols, 400);
  ASSERT_EQ(top.rgb.rows, 200);
  // Row 0 is at y = +1; the box centre (2, 0.3) is column 200, row 70.
  EXPECT_EQ(label_id(top.labels.at<uint16_t>(70, 200)), scene.object("block").id);
  EXPECT_NEAR(top.depth.at<float>(70, 200), 1.5, 1e-4);
  EXPECT_EQ(label_class(top.labels.at<uint16_t>(190, 10)), SurfaceClass::floor);
}

TEST(Render, RobotAppearsInItsOwnCamera) {
  const Scene scene = parse_scene(kPlaneAndBox, "plane_and_box.yaml");
  const robot::RobotModel nao = robot::RobotModel::nao();
  Renderer renderer(scene, nao);
  auto q = nao.zero_configuration();
  q[nao.variable_index("HeadPitch")] = 0.5;   // look down at the arms held forward
  const Pose3 world_from_torso = geometry::pose_from_xyz_rpy(0, 0, 0.333, 0, 0, 0);
  std::vector<Pose3> poses;
  for (const auto& p : nao.link_poses<double>(q)) poses.push_back(world_from_torso * p);
  renderer.set_robot(poses);
  const camera::CameraModel model(camera::Intrinsics::from_fov(320, 240, 1.06, 0.83));
  const CameraRays rays = CameraRays::of(model);
  const Pose3 camera = poses[nao.link_index("CameraTop_optical")];
  auto count_robot = [&](std::map<int, int>* per_link) {
    const RenderImages img = renderer.render(rays, camera, kLabels | kDepth);
    int n = 0;
    for (int v = 0; v < img.labels.rows; ++v)
      for (int u = 0; u < img.labels.cols; ++u) {
        uint16_t l = img.labels.at<uint16_t>(v, u);
        if (label_class(l) != SurfaceClass::robot) continue;
        ++n;
        if (per_link) (*per_link)[label_id(l) - 1]++;
        EXPECT_LT(img.depth.at<float>(v, u), 0.5f);
      }
    return n;
  };
  std::map<int, int> links;
  EXPECT_GT(count_robot(&links), 1000);
  EXPECT_TRUE(links.count(nao.link_index("l_wrist")) || links.count(nao.link_index("l_hand_marker")));
  EXPECT_TRUE(links.count(nao.link_index("r_wrist")) || links.count(nao.link_index("r_hand_marker")));
  renderer.set_robot_visible(false);
  EXPECT_EQ(count_robot(nullptr), 0);
  EXPECT_THROW(renderer.set_robot(std::vector<Pose3>(3)), std::invalid_argument);
}

TEST(Materials, ProceduralPatternsAreDeterministicAndPeriodic) {
  using K = Material::Kind;
  for (K kind : {K::checker, K::wood, K::parquet, K::carpet, K::tiles, K::noise}) {
    Material m;
    m.name = "m" + std::to_string(static_cast<int>(kind));
    m.kind = kind;
    m.scale = 0.1;
    m.contrast = 0.3;
    const double period = pattern_period(m);
    double variation = 0;
    for (int i = 0; i < 50; ++i) {
      const double u = 0.0137 * i * i + 0.0031, v = 0.29 * i + 0.0017;   // off pattern edges
      const Vector3d a = procedural_albedo(m, u, v);
      EXPECT_TRUE(a.isApprox(procedural_albedo(m, u, v))) << "deterministic";
      EXPECT_TRUE(a.isApprox(procedural_albedo(m, u + period, v - 2 * period), 1e-6)) << static_cast<int>(kind);
      EXPECT_TRUE((a.array() >= 0).all() && (a.array() <= 1).all());
      variation += (a - procedural_albedo(m, u + 0.031, v + 0.047)).norm();
    }
    EXPECT_GT(variation, 0.05) << "kind " << static_cast<int>(kind) << " shows no pattern";
    const auto texture = Texture::baked(m);
    EXPECT_EQ(texture, Texture::baked(m)) << "baked once per process";
    EXPECT_GT(texture->num_levels(), 5);
    EXPECT_EQ(texture->period().x(), static_cast<float>(period));
  }
  Material solid;
  solid.color = {0.2, 0.4, 0.6};
  EXPECT_TRUE(Texture::bake(solid).is_constant());
  EXPECT_TRUE(Texture::bake(solid).sample(1.0f, 2.0f, 0.01f).isApprox(Eigen::Vector3f(0.2f, 0.4f, 0.6f)));
}

TEST(Materials, MissingImageAtBakeTimeNamesTheMaterial) {
  Material m;
  m.name = "poster";
  m.kind = Material::Kind::image;
  m.image_path = "/nonexistent/poster.png";
  m.file = "scene.yaml";
  m.line = 7;
  try {
    Texture::bake(m);
    FAIL();
  } catch (const SceneError& e) {
    EXPECT_EQ(e.line(), 7);
    EXPECT_NE(std::string(e.what()).find("poster"), std::string::npos);
  }
}

}  // namespace

#include <humanav/camera/camera_model.hpp>

#include <gtest/gtest.h>

#include <random>

using namespace humanav::camera;
using humanav::geometry::pose_from_xyz_rpy;
using humanav::geometry::Pose3;

TEST(CameraModel, ProjectUnprojectRoundTripWithDistortion) {
  Intrinsics k{640, 480, 556.85, 555.90, 309.37, 230.59, -0.0545};
  CameraModel cam(k);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 639), v(0, 479);
  for (int i = 0; i < 500; ++i) {
    Eigen::Vector2d px(u(rng), v(rng));
    Eigen::Vector3d ray = cam.unproject(px);
    auto back = cam.project(ray * 2.5);
    ASSERT_TRUE(back);
    EXPECT_LT((*back - px).norm(), 1e-9);
  }
  EXPECT_FALSE(cam.project({0, 0, -1}));
}

TEST(CameraModel, TemplatedProjectionMatches) {
  Intrinsics k{640, 480, 550, 551, 320, 240, 0.03};
  CameraModel cam(k);
  double params[5] = {k.fx, k.fy, k.cx, k.cy, k.kappa};
  Eigen::Vector3d p(0.3, -0.2, 1.7);
  EXPECT_LT((project<double>(params, p) - *cam.project(p)).norm(), 1e-12);
}

TEST(CameraModel, FovGivesNaoFocalLength) {
  auto k = Intrinsics::from_fov(640, 480, 60.9 * M_PI / 180, 47.6 * M_PI / 180);
  EXPECT_NEAR(k.fx, 544, 10);
  EXPECT_NEAR(k.fy, 544, 10);
}

TEST(CameraModel, OpticalFrameLooksAlongLinkX) {
  Pose3 o = optical_from_link();
  EXPECT_LT((o.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-12);   // forward
  EXPECT_LT((o.linear() * Eigen::Vector3d::UnitX() + Eigen::Vector3d::UnitY()).norm(), 1e-12);   // right
  EXPECT_LT((o.linear() * Eigen::Vector3d::UnitY() + Eigen::Vector3d::UnitZ()).norm(), 1e-12);   // down
}

TEST(PlaneHomography, MapsFloorPointsBetweenViews) {
  Intrinsics k{640, 480, 550, 550, 320, 240, 0.0};
  CameraModel cam(k);
  // Cameras 0.45 m above the floor, looking forward and down, second one moved and turned.
  Pose3 world_from_cam0 = pose_from_xyz_rpy(0, 0, 0.45, 0, 0.5, 0) * optical_from_link();
  Pose3 world_from_cam1 = pose_from_xyz_rpy(0.08, 0.02, 0.44, 0.03, 0.52, 0.1) * optical_from_link();
  Pose3 floor = Pose3::Identity();
  Eigen::Matrix3d H = plane_homography(k.K(), world_from_cam0.inverse() * floor, world_from_cam1.inverse() * floor);
  for (double x : {0.6, 0.9, 1.4})
    for (double y : {-0.3, 0.0, 0.25}) {
      Eigen::Vector3d p(x, y, 0);
      auto a = cam.project(world_from_cam0.inverse() * p);
      auto b = cam.project(world_from_cam1.inverse() * p);
      ASSERT_TRUE(a && b);
      Eigen::Vector3d mapped = H * Eigen::Vector3d(a->x(), a->y(), 1);
      EXPECT_LT((mapped.head<2>() / mapped.z() - *b).norm(), 1e-9);
    }
}

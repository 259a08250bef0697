#include <humanav/geometry/se3.hpp>

#include <gtest/gtest.h>

using namespace humanav::geometry;

TEST(Geometry, RpyRoundTrip) {
  for (double r : {-0.4, 0.0, 0.7})
    for (double p : {-1.2, 0.1, 1.0})
      for (double y : {-3.0, 0.5, 2.9}) {
        auto v = rpy_from_rotation(rotation_from_rpy(r, p, y));
        EXPECT_NEAR(v[0], r, 1e-12);
        EXPECT_NEAR(v[1], p, 1e-12);
        EXPECT_NEAR(v[2], y, 1e-12);
      }
}

TEST(Geometry, CompoundingOperatorsInvertEachOther) {
  Pose3 a = pose_from_xyz_rpy(1, 2, 0.3, 0.1, -0.05, 1.2);
  Pose3 b = pose_from_xyz_rpy(1.1, 2.3, 0.31, 0.08, -0.02, 1.4);
  Pose3 u = relative(a, b);  // b ⊖ a
  EXPECT_LT((compose(a, u).matrix() - b.matrix()).norm(), 1e-12);
  Pose2 pa{1, 2, 0.5}, pb{1.5, 1.7, -2.9};
  Pose2 d = relative(pa, pb);
  Pose2 back = compose(pa, d);
  EXPECT_NEAR(back.x, pb.x, 1e-12);
  EXPECT_NEAR(back.y, pb.y, 1e-12);
  EXPECT_NEAR(back.theta, pb.theta, 1e-12);
}

TEST(Geometry, AxisAngleMatchesEigen) {
  Eigen::Vector3d axis = Eigen::Vector3d(0, 0.7071, -0.7071).normalized();
  EXPECT_LT((axis_angle_rotation<double>(axis, 0.8) - Eigen::AngleAxisd(0.8, axis).toRotationMatrix()).norm(), 1e-12);
  EXPECT_NEAR(normalize_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(normalize_angle(-3 * M_PI / 2), M_PI / 2, 1e-12);
}

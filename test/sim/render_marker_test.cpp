// The end-effector checkerboards must be found by OpenCV's findChessboardCorners in the top
// camera's 640x480 image with the marker 0.25 - 0.4 m in front of it (thesis 2.2), at the pixels
// the true robot's kinematics and camera project its corners to.

#include <humanav/robot/robot_model.hpp>
#include <humanav/sim/mesh.hpp>
#include <humanav/sim/renderer.hpp>
#include <humanav/sim/scene.hpp>
#include <humanav/sim/true_robot.hpp>

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>

namespace {

using namespace humanav;
using namespace humanav::sim;
using geometry::Pose3;

struct Pose {
  robot::JointVector<double> q;
  std::vector<Pose3> world_from_link;
  double facing = -1;   // cosine between the plate normal and the direction to the camera
};

class MarkerDetection : public ::testing::Test {
 protected:
  MarkerDetection()
      : scene_(load_scene(world_path("calibration_stage"))),
        robot_(TrueRobot::draw(robot::RobotModel::nao(), RobotErrorModel{})),
        camera_(robot_.top_camera),
        renderer_(std::make_unique<Renderer>(scene_, robot_.model)),
        rays_(CameraRays::of(camera_)) {}

  std::vector<Pose3> placed(const robot::JointVector<double>& q) const {
    const Pose3 world_from_torso = geometry::to_pose3(scene_.robot.pose, scene_.robot.fixed_base_height);
    std::vector<Pose3> poses;
    for (const auto& p : robot_.model.link_poses<double>(q + robot_.joint_offsets)) poses.push_back(world_from_torso * p);
    return poses;
  }

  /// How well configuration q shows the marker: the cosine between plate normal and the
  /// direction to the camera, minus penalties for a distance outside [near, far] and for plate
  /// corners outside the image (less 40 px). Positive and penalty-free = a usable view.
  double view_score(const robot::JointVector<double>& q, int marker, double near, double far, bool* usable) const {
    const auto poses = placed(q);
    const Pose3 optical_from_marker = poses[robot_.model.link_index("CameraTop_optical")].inverse() * poses[marker];
    const Eigen::Vector3d p = optical_from_marker.translation();
    double penalty = 10 * std::max({0.0, near - p.norm(), p.norm() - far});
    const Eigen::Vector2d half = 0.5 * MarkerBoard::plate_size();
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0}) {
        const auto px = camera_.project(optical_from_marker * Eigen::Vector3d(sx * half.x(), sy * half.y(), 0));
        if (!px) {
          penalty += 10;
          continue;
        }
        const Eigen::Vector2d lo(40, 40), hi(camera_.width() - 41, camera_.height() - 41);
        penalty += 0.01 * ((lo - *px).cwiseMax(0.0).sum() + (*px - hi).cwiseMax(0.0).sum());
      }
    const double facing = -optical_from_marker.linear().col(2).dot(p.normalized());
    if (penalty == 0 && facing > 0) penalty += 0.5 * occluded_points(poses, marker);   // only worth a render when in view
    *usable = penalty == 0 && facing > 0;
    return facing - penalty;
  }

  /// The configuration of the chain's joints and the head that shows the marker most squarely:
  /// random starts, then hill climbing with shrinking steps (deterministic for a seed).
  /// How many of the plate's centre and (near) corners other links hide from the camera. A hit
  /// on the link carrying the plate counts as seen: a sunk plate shows through it (decal).
  int occluded_points(const std::vector<Pose3>& poses, int marker) const {
    renderer_->set_robot(poses);
    const int carrier = robot_.model.joints()[robot_.model.links()[marker].parent_joint].parent_link;
    const Eigen::Vector3d eye = poses[robot_.model.link_index("CameraTop_optical")].translation();
    const Eigen::Vector2d half = 0.4 * MarkerBoard::plate_size();
    int occluded = 0;
    for (auto [sx, sy] : {std::pair{0.0, 0.0}, {-1.0, -1.0}, {-1.0, 1.0}, {1.0, -1.0}, {1.0, 1.0}}) {
      const auto hit = renderer_->cast(eye, poses[marker] * Eigen::Vector3d(sx * half.x(), sy * half.y(), 0) - eye);
      occluded += !hit || (hit->label != make_label(SurfaceClass::robot, marker + 1) && hit->label != make_label(SurfaceClass::robot, carrier + 1));
    }
    return occluded;
  }

  Pose best_view(const std::string& marker_link, std::vector<std::string> joints, double near, double far, uint64_t seed,
                 const std::map<std::string, double>& fixed = {}) const {
    std::mt19937_64 rng(seed);
    const int marker = robot_.model.link_index(marker_link);
    joints.push_back("HeadYaw");
    joints.push_back("HeadPitch");
    std::vector<const robot::Joint*> chain;
    for (const auto& name : joints) chain.push_back(&robot_.model.joints()[robot_.model.joint_index(name)]);
    robot::JointVector<double> base = robot_.model.zero_configuration();
    for (const auto& [name, value] : fixed) base[robot_.model.variable_index(name)] = value;
    auto clamp_and_mimic = [&](robot::JointVector<double>& q) {
      for (const auto* j : chain) q[j->variable] = std::clamp(q[j->variable], j->lower, j->upper);
      robot_.model.apply_mimic(q);
    };
    Pose best;
    double best_score = -1e9;
    for (int start = 0; start < 16; ++start) {
      // The best of a few hundred random configurations, then refined.
      robot::JointVector<double> q = base, candidate;
      double score = -1e9;
      bool usable = false;
      for (int trial = 0; trial < 300; ++trial) {
        candidate = base;
        for (const auto* j : chain) candidate[j->variable] = std::uniform_real_distribution<double>(j->lower, j->upper)(rng);
        clamp_and_mimic(candidate);
        const double s = view_score(candidate, marker, near, far, &usable);
        if (s > score) score = s, q = candidate;
      }
      for (int step = 0; step < 600; ++step) {
        const double sigma = 0.3 * std::pow(0.01, step / 600.0);
        candidate = q;
        for (const auto* j : chain) candidate[j->variable] += std::normal_distribution<double>(0.0, sigma)(rng);
        clamp_and_mimic(candidate);
        const double s = view_score(candidate, marker, near, far, &usable);
        if (s > score) score = s, q = candidate;
      }
      view_score(q, marker, near, far, &usable);
      if (usable && score > best_score) best_score = score, best = {q, placed(q), score};
    }
    return best;
  }

  /// Renders the view, finds the board and returns the largest distance (px) between a detected
  /// corner and the nearest projected one; -1 if the board is not found.
  double detect(const Pose& view, const std::string& marker_link, cv::Mat* image = nullptr) {
    renderer_->set_robot(view.world_from_link);
    const Pose3& camera = view.world_from_link[robot_.model.link_index("CameraTop_optical")];
    const RenderImages img = renderer_->render(rays_, camera, kColor);
    cv::Mat gray;
    cv::cvtColor(img.rgb, gray, cv::COLOR_RGB2GRAY);
    if (image) *image = img.rgb;
    std::vector<cv::Point2f> corners;
    if (!cv::findChessboardCorners(gray, cv::Size(MarkerBoard::corners_x, MarkerBoard::corners_y), corners,
                                   cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
      return -1;
    cv::cornerSubPix(gray, corners, cv::Size(3, 3), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
    const Pose3 optical_from_marker = camera.inverse() * view.world_from_link[robot_.model.link_index(marker_link)];
    double worst = 0;
    for (const auto& c : MarkerBoard::inner_corners()) {
      const Eigen::Vector2d projected = *camera_.project(optical_from_marker * c);
      double nearest = 1e9;
      for (const auto& d : corners) nearest = std::min(nearest, (Eigen::Vector2d(d.x, d.y) - projected).norm());
      worst = std::max(worst, nearest);
    }
    return worst;
  }

  Scene scene_;
  TrueRobot robot_;
  camera::CameraModel camera_;
  std::unique_ptr<Renderer> renderer_;
  CameraRays rays_;
};

const std::vector<std::string> kLeftArm{"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw"};
const std::vector<std::string> kRightArm{"RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};
const std::vector<std::string> kLeftLeg{"LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll"};
// Arms hanging at the sides, out of the way of a view down at the feet.
const std::map<std::string, double> kArmsDown{{"LShoulderPitch", 1.4}, {"LShoulderRoll", 0.25}, {"RShoulderPitch", 1.4}, {"RShoulderRoll", -0.25}};

// The Nao's arm is short for its head: beyond ~0.27 m from the top camera the hand can no longer
// turn its back (the plate) towards the camera (the best view found is then < 45 deg off).
TEST_F(MarkerDetection, HandBoardsAreFoundNearAndFar) {
  for (const auto& [marker, arm] : {std::pair{"l_hand_marker", kLeftArm}, std::pair{"r_hand_marker", kRightArm}}) {
    for (auto [near, far] : {std::pair{0.18, 0.23}, std::pair{0.22, 0.27}}) {
      SCOPED_TRACE(std::string(marker) + " at " + std::to_string(near) + ".." + std::to_string(far) + " m");
      const Pose view = best_view(marker, arm, near, far, 7);
      ASSERT_GT(view.facing, 0.7) << "no configuration shows the marker";
      const double error = detect(view, marker);
      EXPECT_GE(error, 0.0) << "findChessboardCorners did not find the board";
      EXPECT_LT(error, 0.5) << "px between detected and projected corners";
    }
  }
}

// Raising a leg forward brings its foot's board to 0.25 - ~0.37 m of the top camera.
TEST_F(MarkerDetection, FootBoardsAreFoundWithTheLegRaised) {
  // RHipYawPitch follows LHipYawPitch (one motor).
  const std::vector<std::string> right_leg{"LHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll"};
  for (const auto& [marker, leg] : {std::pair{"l_foot_marker", kLeftLeg}, std::pair{"r_foot_marker", right_leg}}) {
    for (auto [near, far] : {std::pair{0.25, 0.3}, std::pair{0.3, 0.36}}) {
      SCOPED_TRACE(std::string(marker) + " at " + std::to_string(near) + ".." + std::to_string(far) + " m");
      const Pose view = best_view(marker, leg, near, far, 11, kArmsDown);
      ASSERT_GT(view.facing, 0.7) << "no configuration shows the foot marker";
      const double error = detect(view, marker);
      EXPECT_GE(error, 0.0) << "findChessboardCorners did not find the board";
      EXPECT_LT(error, 0.5);
    }
  }
}

TEST_F(MarkerDetection, SunkPlateStillShowsThroughItsLink) {
  // Move the left hand's plate 4 mm into the wrist (a bad hand-measured mount): the plate is drawn
  // as a decal on the link's surface, so the board is still detected.
  robot::RobotModel model = robot_.model;
  const int joint = model.joint_index("l_hand_marker_joint");
  Pose3 origin = model.joints()[joint].origin;
  origin.translation().z() -= 0.004;
  model.set_joint_origin(joint, origin);
  robot_.model = model;
  renderer_ = std::make_unique<Renderer>(scene_, model);
  const Pose view = best_view("l_hand_marker", kLeftArm, 0.2, 0.25, 3);
  ASSERT_GT(view.facing, 0.7);
  const double error = detect(view, "l_hand_marker");
  EXPECT_GE(error, 0.0);
  EXPECT_LT(error, 0.5);
}

}  // namespace

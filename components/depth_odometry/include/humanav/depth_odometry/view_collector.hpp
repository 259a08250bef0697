#pragma once
// The combined depth cloud of thesis 5.5: while the robot stands (it pauses about 0.5 s every
// second step), the head looks left and right (yaw +-17 deg, camera pitched 50 deg down) and the
// two depth clouds are joined into one wide cloud. The collector is passive: whoever moves the
// head (the navigator) sends the joint trajectory; the collector only watches the clouds, the
// joints and the odometry and keeps
//   * clouds taken while the robot stands: the torso moved less than still_translation /
//     still_rotation over the last settle_s according to odometry, the walk status (if known)
//     is not walking, and the head has been still for head_still_s;
//   * per head direction the newest such cloud, transformed into the odom frame with FK
//     (calibrated model, joints at the cloud's stamp) and the odometry pose at its stamp
//     (eq. 5.1: T(x) F_C^T(theta, q_t) p);
// and emits one combined cloud when two views of the same stop are 2 view_yaw apart (left and
// right of a centre, which the navigator may turn up to max_centre_yaw toward unknown terrain). A new stop begins
// when the torso has moved since the last combined cloud. The depth_odometry and heightmap
// components run the same collector on the same inputs, so they form the same combined clouds
// with the same reference stamp (the newer view's).

#include <humanav/robot/calibration.hpp>
#include <humanav/robot/state_buffer.hpp>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace humanav::depth_odometry {

struct ViewOptions {
  double view_yaw = 17.0 * M_PI / 180;        // thesis 5.5: head yaw +-17 deg
  double yaw_tolerance = 4.0 * M_PI / 180;     // two views 2 view_yaw apart within twice this (and at one pitch within this) form a pair
  double max_centre_yaw = 75.0 * M_PI / 180;   // the pair's centre may turn this far (toward unknown terrain, along a sideways path)
  double settle_s = 0.5;                       // thesis 5.5: the robot waits ~0.5 s before recording
  double head_still_s = 0.2;                   // the head joints unchanged for this long ...
  double head_still_angle = 0.2 * M_PI / 180;  // ... within this angle
  double still_translation = 0.01;             // m over settle_s: the torso stands (IMU noise tilts FK odometry by ~0.3 deg)
  double still_rotation = 1.0 * M_PI / 180;    // rad over settle_s
  double min_range = 0.3, max_range = 4.0;     // m: points used (the Xtion's useful range, nao.md)
  // A robot that looks again without moving (no plan yet, a planner that started late) gets a
  // combined cloud again from views this long after the last one: the hold of the views that
  // formed it lasts 0.8 s, the next look starts seconds later.
  double repeat_after_s = 2.0;
  std::string head_yaw_joint = "HeadYaw", head_pitch_joint = "HeadPitch";
  /// Two head angles (yaw or pitch) that count as one direction.
  bool same_angle(double a, double b) const { return std::abs(a - b) <= yaw_tolerance; }
};

/// Why the options are unusable (empty when fine).
std::string validate(const ViewOptions& options);

/// One view: its points in the odom frame (per odometry), the camera position and each point's range.
struct View {
  int64_t stamp_ns = 0;
  pcl::PointCloud<pcl::PointXYZ>::Ptr points;   // odom frame
  std::vector<float> ranges;                     // distance from the camera per point (m)
  Eigen::Vector3d camera_in_odom = Eigen::Vector3d::Zero();
  geometry::Pose3 torso_in_odom;                 // odometry at the stamp
  geometry::Pose3 stance_sole_in_odom;
  double head_yaw = 0;
  double head_pitch = 0;
};

/// The two views of one stop joined (thesis 5.5), in the odom frame of the odometry.
struct CombinedCloud {
  int64_t stamp_ns = 0;                          // reference stamp: the newer view's
  geometry::Pose3 torso_in_odom;                 // odometry at the reference stamp (x_hat_t)
  geometry::Pose3 stance_sole_in_odom;           // odometry's stance sole at the reference stamp
  pcl::PointCloud<pcl::PointXYZ>::Ptr points;    // both views, odom frame
  std::vector<float> ranges;                     // per point, distance from its camera (m)
  std::array<Eigen::Vector3d, 2> cameras_in_odom;   // where the older / newer view's points were seen from
  size_t newer_first = 0;                          // index of the newer view's first point
  std::array<int64_t, 2> view_stamps{};
  double head_pitch = 0;                         // both views' (the navigator raises them beside tall obstacles)
  bool same_place = false;                       // the robot has not moved since the last combined cloud
};

/// What add_cloud made of a cloud: an error (bad input, dropped), a note why it was not kept
/// (robot moving, head not at a view ...), or a completed combined cloud.
struct CloudResult {
  std::string error;
  std::string not_used;
  std::optional<CombinedCloud> combined;
};

class ViewCollector {
 public:
  ViewCollector(const robot::RobotModel& nominal, const ViewOptions& options = {});

  /// The calibrated robot (chapter 2) for FK from now on.
  void set_robot(const robot::CalibratedRobot& robot);
  /// Encoder readings in the nominal model's variable order; returns why they are refused.
  std::string add_joints(int64_t stamp_ns, const Eigen::VectorXd& positions);
  /// FK odometry (B.1): torso and stance sole in the odom frame; returns why it is refused.
  std::string add_odometry(int64_t stamp_ns, const geometry::Pose3& torso_in_odom, const geometry::Pose3& stance_sole_in_odom);
  /// The walk controller's state (optional input): walking vetoes standing still.
  void add_walk_status(int64_t stamp_ns, bool walking);
  /// A depth cloud (organized or not, NaN allowed) in the camera frame `frame` (a link of the model).
  CloudResult add_cloud(int64_t stamp_ns, const std::string& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud);

  const ViewOptions& options() const { return options_; }
  /// Combined clouds emitted so far.
  int combined_count() const { return combined_count_; }

 private:
  std::string standing_still(int64_t stamp_ns) const;
  std::string head_still(int64_t stamp_ns) const;
  const robot::Chain* chain_to(const std::string& frame);
  std::optional<View> make_view(int64_t stamp_ns, const std::string& frame, const pcl::PointCloud<pcl::PointXYZ>& cloud,
                                std::string& error);
  CombinedCloud combine(const View& a, const View& b) const;
  bool same_place(const geometry::Pose3& a, const geometry::Pose3& b) const;

  robot::RobotModel nominal_;
  ViewOptions options_;
  robot::CalibratedRobot robot_;
  int head_yaw_var_, head_pitch_var_;
  std::map<std::string, std::optional<robot::Chain>> chains_;   // torso -> frame
  robot::JointBuffer joints_;
  robot::PoseBuffer torso_, stance_;
  std::deque<std::pair<int64_t, bool>> walking_;   // walk status transitions
  static constexpr size_t kMaxCandidates = 6;
  std::vector<View> candidates_;                   // views of the current stop, the newest per head yaw
  std::optional<geometry::Pose3> last_combined_torso_;
  int64_t last_combined_ns_ = 0;
  double last_combined_pitch_ = 0;
  int combined_count_ = 0;
};

}  // namespace humanav::depth_odometry

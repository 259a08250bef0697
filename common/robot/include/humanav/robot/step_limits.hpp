#pragma once
// The Nao walking controller's step geometry (thesis 5.4, shared/reference/nao.md), shared by the
// simulator's walking engine (what the robot accepts) and the footstep planner (what it may plan),
// so that the two cannot disagree. Steps are stated for a LEFT swing foot relative to the right
// stance foot (y to the left, "outward"); a right swing foot is checked mirrored.

#include <humanav/geometry/se3.hpp>
#include <humanav/robot/odometry.hpp>

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>

namespace humanav::robot {

/// Admissible range of a step in the outward (left-swing) convention.
struct StepRange {
  double x_min, x_max;            // forward (m)
  double y_min, y_max;            // outward lateral distance between the soles (m)
  double theta_min, theta_max;    // outward rotation (rad); positive turns the toes away from the stance foot
  double height_min, height_max;  // landing height relative to the stance sole (m)
  bool mirror_theta = false;      // also accept -theta (the T-step turns either way)
};

/// What the Nao's walking controller accepts per action kind (nao.md, docs/walking.md): the one
/// definition the simulator's engine (sim::ControllerLimits), the footstep planner and the
/// navigator's footstep executor share.
struct NaoStepLimits {
  // The manufacturer controller: 8 cm forward, 4 cm back, 16 cm sideways, |theta| <= 0.5
  // (covers the 12 reference steps of nao.md); the foot width is the minimal separation.
  StepRange planar{-0.04, 0.08, 0.088, 0.16, -0.5, 0.5, 0.0, 0.0};
  // T-step: the swing foot turned by 90 degrees (+-0.2 rad) next to the stance foot.
  StepRange t_step{-0.04, 0.08, 0.088, 0.16, M_PI / 2 - 0.2, M_PI / 2 + 0.2, 0.0, 0.0, true};
  // Step-over: a wide lateral step from the T posture over a bar up to 6 cm high and wide.
  StepRange over{-0.14, 0.12, 0.088, 0.22, -M_PI / 2 - 0.2, M_PI / 2 + 0.2, 0.0, 0.0};
  // Step-onto / step-down: height difference in [-7, 7] cm (thesis 5.4).
  StepRange onto{-0.14, 0.12, 0.088, 0.22, -M_PI / 2 - 0.2, M_PI / 2 + 0.2, -0.07, 0.07};
  StepRange down{-0.14, 0.12, 0.088, 0.22, -M_PI / 2 - 0.2, M_PI / 2 + 0.2, -0.07, 0.07};
};

/// The sole's footprint in the sole frame: the URDF foot box, 0.16 x 0.088 m, centred 2 cm ahead
/// of the ankle and `outward_y` (6 mm) to the foot's outer side. The Nao's foot reaches farther
/// outward than inward of the ankle (its FSRs: 3 cm out, 2.3 cm in; the Nao footstep planner's
/// footprint origin shift of 6 mm), so feet standing 9.5 cm apart leave 1.9 cm between them.
struct Footprint {
  double length = 0.16, width = 0.088, center_x = 0.02, outward_y = 0.006;

  /// The footprint's centre in the sole frame of `foot` (+y is the left foot's outer side).
  Eigen::Vector2d centre(Foot foot) const { return {center_x, foot == Foot::left ? outward_y : -outward_y}; }
  /// The centre of `foot`'s footprint with its sole at `sole`, in the frame `sole` is given in.
  Eigen::Vector2d centre_at(Foot foot, const geometry::Pose2& sole) const;
  /// Whether `point` (in the frame `sole` is given in) lies on the footprint grown by `grow`.
  bool contains(Foot foot, const geometry::Pose2& sole, const Eigen::Vector2d& point, double grow) const;
};

/// "3.2 cm", "0.45 rad": units in the reasons a step is refused.
std::string format_cm(double metres);
std::string format_rad(double radians);

/// Why the planar part (x, y, theta) of `outward` leaves `range`, e.g. "forward displacement
/// 9 cm outside [-4 cm, 8 cm]", or nullopt when it is inside.
std::optional<std::string> step_range_violation(const StepRange& range, const geometry::Pose2& outward);
/// The same test without the explanation (a planner's inner loop).
bool within_step_range(const StepRange& range, const geometry::Pose2& outward);
/// Why `height` leaves [height_min, height_max], or nullopt.
std::optional<std::string> height_range_violation(const StepRange& range, double height);

/// Corners of the footprint of `which` foot with its sole at `sole`, grown by `grow` on each side.
std::array<Eigen::Vector2d, 4> footprint_corners(const Footprint& foot, Foot which, const geometry::Pose2& sole,
                                                 double grow);

/// Whether the left swing footprint at `outward` overlaps the right stance footprint at the origin
/// when both are grown by half of `clearance` (the controller's foot-collision clipping would
/// then move it).
bool footprints_overlap(const geometry::Pose2& outward, const Footprint& foot, double clearance);

}  // namespace humanav::robot

#pragma once
// The robot's collision geometry as FCL objects: self-collision checks (adjacent links and
// pairs touching in the zero posture are allowed) and the objects for checks against a world.

#include <humanav/robot/robot_model.hpp>

#include <fcl/fcl.h>

#include <memory>
#include <set>
#include <utility>
#include <vector>

namespace humanav::robot {

/// One FCL object per shape of the model.
struct CollisionBody {
  int link;
  int shape;   // index in links()[link].shapes
  std::shared_ptr<fcl::CollisionObjectd> object;
};

std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const Shape& shape, double padding = 0.0);

class RobotCollisionModel {
 public:
  /// `padding` inflates every shape (safety margin), `reference` is the posture whose
  /// touching pairs are allowed (zero configuration when empty).
  explicit RobotCollisionModel(const RobotModel& model, double padding = 0.0,
                               const JointVector<double>& reference = JointVector<double>());

  /// Places the bodies: link poses in a common frame (e.g. from RobotModel::link_poses,
  /// optionally premultiplied by the torso's world pose).
  void update(const std::vector<Pose3>& link_poses);
  /// Link pairs (a < b) in contact that are not allowed to touch.
  std::vector<std::pair<int, int>> self_collisions() const;
  bool in_self_collision() const { return !self_collisions().empty(); }

  const std::vector<CollisionBody>& bodies() const { return bodies_; }
  bool allowed(int link_a, int link_b) const;
  const RobotModel& model() const { return model_; }

 private:
  void allow_adjacent();
  void allow_touching_in(const JointVector<double>& q);

  const RobotModel& model_;
  std::vector<CollisionBody> bodies_;
  std::set<std::pair<int, int>> allowed_;
};

}  // namespace humanav::robot

#pragma once
// Whole-body collision of the robot with the world and with itself (FCL), and the counting of
// collisions on the rising edge of each touching pair.
//
// A sole standing on walkable ground is not a collision: the URDF's foot boxes stop 5 mm above
// the sole, so they only touch the ground when the foot sinks in (ramps, uneven landings). The
// bottom of a foot's sole box touching a walkable object at that object's top surface is
// support; touching a side face (a stubbed toe), touching with the top of the foot, or anything
// else with any link is a collision. The two foot boxes
// bound the real feet's rounded rubber soles: feet brushing each other by a few millimetres (the
// joint offsets of the true robot shift them that much at the 7 mm standing gap) are no
// self-collision; deeper overlaps are.

#include <humanav/robot/collision.hpp>
#include <humanav/sim/scene_geometry.hpp>
#include <humanav/sim/walking_types.hpp>

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace humanav::sim {

struct WorldCollisionOptions {
  std::vector<std::string> foot_links{"l_ankle", "r_ankle"};
  double support_tolerance = 0.01;    // contact this close to the top surface of walkable ground is support (m)
  double sole_band = 0.01;            // ... and this close to the bottom of the sole box (m)
  double max_support_depth = 0.02;    // deeper than this a foot is stuck in the ground: a collision
  double foot_brush_tolerance = 0.005; // feet overlapping each other less than this do not count (m)
};

class WorldCollision {
 public:
  /// Keeps references to `model` and `world`.
  WorldCollision(const robot::RobotModel& model, const SceneGeometry& world, WorldCollisionOptions options = {});

  /// Places the robot: poses of all links in the world frame.
  void place_robot(const std::vector<Pose3>& world_from_link);
  /// Robot links touching world objects (one contact per link and object, the deepest),
  /// without feet resting on walkable support. Uses the world's current object poses.
  std::vector<Contact> world_contacts() const;
  /// Link pairs of the robot touching that may not (robot::RobotCollisionModel rules).
  std::vector<SelfContact> self_contacts() const;

  const robot::RobotCollisionModel& robot() const { return robot_; }

 private:
  bool is_support(const robot::CollisionBody& foot, const WorldBody& body, const fcl::Contactd& contact) const;
  double penetration(int link_a, int link_b) const;

  const robot::RobotModel& model_;
  const SceneGeometry& world_;
  WorldCollisionOptions options_;
  robot::RobotCollisionModel robot_;
  std::set<int> foot_links_;
  std::map<int, int> sole_shape_;   // foot link -> its sole box (the largest box of the link)
};

/// Counts pairs that start touching: a pair in contact over many ticks is one collision.
class RisingEdgeCounter {
 public:
  using Pair = std::pair<std::string, std::string>;
  /// The pairs touching now; returns those that were not touching before.
  std::vector<Pair> update(const std::set<Pair>& touching);
  uint32_t count() const { return count_; }
  /// Collisions per pair so far.
  const std::map<Pair, uint32_t>& per_pair() const { return per_pair_; }
  void clear_active() { active_.clear(); }

 private:
  std::set<Pair> active_;
  std::map<Pair, uint32_t> per_pair_;
  uint32_t count_ = 0;
};

}  // namespace humanav::sim

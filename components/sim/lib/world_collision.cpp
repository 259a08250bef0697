#include <humanav/sim/world_collision.hpp>

#include <algorithm>
#include <cmath>

namespace humanav::sim {

WorldCollision::WorldCollision(const robot::RobotModel& model, const SceneGeometry& world, WorldCollisionOptions options)
    : model_(model), world_(world), options_(std::move(options)), robot_(model) {
  for (const auto& name : options_.foot_links) {
    auto link = model.find_link(name);
    if (!link) continue;
    foot_links_.insert(*link);
    const auto& shapes = model.links()[*link].shapes;
    double largest = 0;
    for (int s = 0; s < static_cast<int>(shapes.size()); ++s) {
      const double area = shapes[s].size.x() * shapes[s].size.y();
      if (shapes[s].kind == robot::Shape::Kind::box && area > largest) largest = area, sole_shape_[*link] = s;
    }
  }
}

void WorldCollision::place_robot(const std::vector<Pose3>& world_from_link) { robot_.update(world_from_link); }

bool WorldCollision::is_support(const robot::CollisionBody& foot, const WorldBody& body,
                                const fcl::Contactd& contact) const {
  if (!body.walkable) return false;
  auto sole = sole_shape_.find(foot.link);
  if (sole == sole_shape_.end() || sole->second != foot.shape) return false;
  if (contact.penetration_depth > options_.max_support_depth) return false;
  // Only the underside of the sole box carries the robot.
  const Eigen::Vector3d p = contact.pos;
  const Eigen::Vector3d in_box = foot.object->getTransform().inverse() * p;
  const double half_height = 0.5 * model_.links()[foot.link].shapes[foot.shape].size.z();
  if (in_box.z() > -half_height + options_.sole_band) return false;
  auto top = world_.surface_height(p.x(), p.y(), p.z() + options_.support_tolerance);
  return top && std::abs(p.z() - *top) <= options_.support_tolerance;
}

std::vector<Contact> WorldCollision::world_contacts() const {
  std::map<std::pair<int, int>, Contact> deepest;  // (link, object) -> contact
  fcl::CollisionRequestd request(4, true);
  for (const auto& r : robot_.bodies()) {
    const auto& robot_box = r.object->getAABB();
    for (const auto& w : world_.bodies()) {
      if (!robot_box.overlap(w.collision->getAABB())) continue;
      fcl::CollisionResultd result;
      if (fcl::collide(r.object.get(), w.collision.get(), request, result) == 0) continue;
      for (size_t i = 0; i < result.numContacts(); ++i) {
        const auto& c = result.getContact(i);
        if (is_support(r, w, c)) continue;
        auto key = std::make_pair(r.link, w.object);
        auto it = deepest.find(key);
        if (it == deepest.end() || c.penetration_depth > it->second.depth)
          deepest[key] = Contact{model_.links()[r.link].name, w.name, c.pos, c.penetration_depth};
      }
    }
  }
  std::vector<Contact> contacts;
  for (auto& [key, contact] : deepest) contacts.push_back(std::move(contact));
  return contacts;
}

double WorldCollision::penetration(int link_a, int link_b) const {
  double deepest = 0;
  fcl::CollisionRequestd request(4, true);
  for (const auto& a : robot_.bodies())
    for (const auto& b : robot_.bodies()) {
      if (a.link != link_a || b.link != link_b) continue;
      fcl::CollisionResultd result;
      fcl::collide(a.object.get(), b.object.get(), request, result);
      for (size_t i = 0; i < result.numContacts(); ++i) deepest = std::max(deepest, result.getContact(i).penetration_depth);
    }
  return deepest;
}

std::vector<SelfContact> WorldCollision::self_contacts() const {
  std::vector<SelfContact> out;
  for (const auto& [a, b] : robot_.self_collisions()) {
    const bool feet = foot_links_.count(a) && foot_links_.count(b);
    if (feet && penetration(a, b) < options_.foot_brush_tolerance) continue;
    out.push_back({model_.links()[a].name, model_.links()[b].name});
  }
  return out;
}

std::vector<RisingEdgeCounter::Pair> RisingEdgeCounter::update(const std::set<Pair>& touching) {
  std::vector<Pair> started;
  for (const auto& pair : touching)
    if (!active_.count(pair)) {
      started.push_back(pair);
      ++per_pair_[pair];
      ++count_;
    }
  active_ = touching;
  return started;
}

}  // namespace humanav::sim

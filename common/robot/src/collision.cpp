#include <humanav/robot/collision.hpp>

namespace humanav::robot {
namespace {

fcl::Transform3d to_fcl(const Pose3& p) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = p.linear();
  t.translation() = p.translation();
  return t;
}

std::pair<int, int> ordered(int a, int b) { return a < b ? std::make_pair(a, b) : std::make_pair(b, a); }

bool touching(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&a, &b, request, result) > 0;
}

}  // namespace

std::shared_ptr<fcl::CollisionGeometryd> make_fcl_geometry(const Shape& s, double padding) {
  switch (s.kind) {
    case Shape::Kind::box:
      return std::make_shared<fcl::Boxd>(s.size.x() + 2 * padding, s.size.y() + 2 * padding, s.size.z() + 2 * padding);
    case Shape::Kind::cylinder: return std::make_shared<fcl::Cylinderd>(s.size.x() + padding, s.size.y() + 2 * padding);
    case Shape::Kind::capsule: return std::make_shared<fcl::Capsuled>(s.size.x() + padding, s.size.y());
    case Shape::Kind::sphere: return std::make_shared<fcl::Sphered>(s.size.x() + padding);
  }
  return nullptr;
}

RobotCollisionModel::RobotCollisionModel(const RobotModel& model, double padding, const JointVector<double>& reference)
    : model_(model) {
  for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
    const auto& shapes = model.links()[l].shapes;
    for (int s = 0; s < static_cast<int>(shapes.size()); ++s)
      bodies_.push_back({l, s, std::make_shared<fcl::CollisionObjectd>(make_fcl_geometry(shapes[s], padding))});
  }
  allow_adjacent();
  allow_touching_in(reference.size() ? reference : model.zero_configuration());
}

void RobotCollisionModel::allow_adjacent() {
  // A link is adjacent to the nearest ancestor that has geometry (shape-less links in between,
  // like the Nao's Elbow or Pelvis, are only joint frames).
  for (int l = 0; l < static_cast<int>(model_.links().size()); ++l) {
    int a = l;
    while (model_.links()[a].parent_joint >= 0) {
      a = model_.joints()[model_.links()[a].parent_joint].parent_link;
      allowed_.insert(ordered(l, a));
      if (!model_.links()[a].shapes.empty()) break;
    }
  }
}

void RobotCollisionModel::allow_touching_in(const JointVector<double>& q) {
  auto poses = model_.link_poses<double>(q);
  update(poses);
  for (size_t i = 0; i < bodies_.size(); ++i)
    for (size_t j = i + 1; j < bodies_.size(); ++j)
      if (bodies_[i].link != bodies_[j].link && touching(*bodies_[i].object, *bodies_[j].object))
        allowed_.insert(ordered(bodies_[i].link, bodies_[j].link));
}

bool RobotCollisionModel::allowed(int a, int b) const { return a == b || allowed_.count(ordered(a, b)) > 0; }

void RobotCollisionModel::update(const std::vector<Pose3>& link_poses) {
  for (auto& b : bodies_) {
    b.object->setTransform(to_fcl(link_poses[b.link] * model_.links()[b.link].shapes[b.shape].origin));
    b.object->computeAABB();
  }
}

std::vector<std::pair<int, int>> RobotCollisionModel::self_collisions() const {
  std::set<std::pair<int, int>> hits;
  for (size_t i = 0; i < bodies_.size(); ++i)
    for (size_t j = i + 1; j < bodies_.size(); ++j) {
      const auto& a = bodies_[i];
      const auto& b = bodies_[j];
      if (allowed(a.link, b.link)) continue;
      if (!a.object->getAABB().overlap(b.object->getAABB())) continue;
      if (touching(*a.object, *b.object)) hits.insert(ordered(a.link, b.link));
    }
  return {hits.begin(), hits.end()};
}

}  // namespace humanav::robot

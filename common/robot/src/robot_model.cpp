#include <humanav/robot/robot_model.hpp>

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <deque>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace humanav::robot {
namespace {

Pose3 to_pose(const urdf::Pose& p) {
  Pose3 t = Pose3::Identity();
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

bool ends_with_capsule_tag(const std::string& name) { return std::regex_search(name, std::regex("_capsule[0-9]*$")); }

std::optional<Shape> to_shape(const urdf::Geometry& g, const urdf::Pose& origin, const std::string& name) {
  Shape s;
  s.origin = to_pose(origin);
  s.name = name;
  switch (g.type) {
    case urdf::Geometry::BOX: {
      auto& b = static_cast<const urdf::Box&>(g);
      s.kind = Shape::Kind::box;
      s.size = {b.dim.x, b.dim.y, b.dim.z};
      return s;
    }
    case urdf::Geometry::CYLINDER: {
      auto& c = static_cast<const urdf::Cylinder&>(g);
      s.kind = ends_with_capsule_tag(name) ? Shape::Kind::capsule : Shape::Kind::cylinder;
      s.size = {c.radius, c.length, 0};
      return s;
    }
    case urdf::Geometry::SPHERE: {
      auto& sp = static_cast<const urdf::Sphere&>(g);
      s.kind = Shape::Kind::sphere;
      s.size = {sp.radius, 0, 0};
      return s;
    }
    default:
      return std::nullopt;  // meshes are not used by humanav's models
  }
}

// urdfdom keeps joints in a map; the configuration order is the order of the file.
std::vector<std::string> joint_names_in_file_order(const std::string& xml) {
  std::vector<std::string> names;
  static const std::regex joint_tag(R"re(<joint\s+[^>]*name\s*=\s*"([^"]+)")re");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), joint_tag); it != std::sregex_iterator(); ++it)
    names.push_back((*it)[1].str());
  return names;
}

JointType to_type(int urdf_type, const std::string& name) {
  switch (urdf_type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS: return JointType::revolute;
    case urdf::Joint::PRISMATIC: return JointType::prismatic;
    case urdf::Joint::FIXED: return JointType::fixed;
    default: throw std::runtime_error("joint " + name + ": only revolute, prismatic and fixed joints are supported");
  }
}

}  // namespace

RobotModel RobotModel::from_urdf_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read URDF " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return from_urdf_string(ss.str(), path);
}

RobotModel RobotModel::from_urdf_string(const std::string& xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) throw std::runtime_error("cannot parse URDF " + source);
  RobotModel m;
  m.name_ = urdf->getName();

  // Links breadth-first from the root so parents come before children.
  std::deque<urdf::LinkConstSharedPtr> queue{urdf->getRoot()};
  std::vector<urdf::JointConstSharedPtr> urdf_joints;
  while (!queue.empty()) {
    auto l = queue.front();
    queue.pop_front();
    Link link;
    link.name = l->name;
    for (auto& c : l->collision_array) {
      if (!c->geometry) continue;
      if (auto s = to_shape(*c->geometry, c->origin, c->name)) link.shapes.push_back(*s);
    }
    for (auto& v : l->visual_array) {  // colours by matching names
      auto it = std::find_if(link.shapes.begin(), link.shapes.end(), [&](const Shape& s) { return s.name == v->name; });
      if (it == link.shapes.end()) continue;
      it->material = v->material_name;
      if (v->material) it->color = {v->material->color.r, v->material->color.g, v->material->color.b};
    }
    m.link_by_name_[link.name] = static_cast<int>(m.links_.size());
    m.links_.push_back(link);
    for (auto& j : l->child_joints) urdf_joints.push_back(j);
    for (auto& c : l->child_links) queue.push_back(c);
  }
  m.root_ = 0;

  // Joints sorted by the position of their child link: parents first.
  std::sort(urdf_joints.begin(), urdf_joints.end(), [&](auto& a, auto& b) {
    return m.link_by_name_.at(a->child_link_name) < m.link_by_name_.at(b->child_link_name);
  });
  for (auto& uj : urdf_joints) {
    Joint j;
    j.name = uj->name;
    j.type = to_type(uj->type, uj->name);
    j.parent_link = m.link_by_name_.at(uj->parent_link_name);
    j.child_link = m.link_by_name_.at(uj->child_link_name);
    j.origin = to_pose(uj->parent_to_joint_origin_transform);
    j.axis = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    if (j.movable()) {
      if (j.axis.norm() < 1e-9) throw std::runtime_error("joint " + j.name + " in " + source + " has a zero axis");
      j.axis.normalize();
    }
    if (uj->limits) {
      j.lower = uj->limits->lower;
      j.upper = uj->limits->upper;
      j.velocity = uj->limits->velocity;
    }
    if (uj->type == urdf::Joint::CONTINUOUS) {
      j.lower = -1e9;
      j.upper = 1e9;
    }
    int index = static_cast<int>(m.joints_.size());
    m.joint_by_name_[j.name] = index;
    m.links_[j.child_link].parent_joint = index;
    m.links_[j.parent_link].child_joints.push_back(index);
    m.joints_.push_back(j);
  }
  for (auto& uj : urdf_joints) {
    if (!uj->mimic) continue;
    Joint& j = m.joints_[m.joint_by_name_.at(uj->name)];
    auto master = m.joint_by_name_.find(uj->mimic->joint_name);
    if (master == m.joint_by_name_.end())
      throw std::runtime_error("joint " + j.name + " in " + source + " mimics unknown joint " + uj->mimic->joint_name);
    j.mimic_master = master->second;
    j.mimic_multiplier = uj->mimic->multiplier;
    j.mimic_offset = uj->mimic->offset;
  }
  for (auto& name : joint_names_in_file_order(xml)) {
    auto it = m.joint_by_name_.find(name);
    if (it == m.joint_by_name_.end() || !m.joints_[it->second].movable()) continue;
    m.joints_[it->second].variable = static_cast<int>(m.variables_.size());
    m.variables_.push_back(it->second);
  }
  return m;
}

std::string RobotModel::nao_urdf_path() {
  if (const char* src = std::getenv("HUMANAV_SOURCE_DIR")) return std::string(src) + "/common/robot/models/nao_h25_v4.urdf";
  return HUMANAV_ROBOT_MODELS_DIR "/nao_h25_v4.urdf";
}

RobotModel RobotModel::nao() { return from_urdf_file(nao_urdf_path()); }

int RobotModel::link_index(const std::string& name) const {
  auto it = link_by_name_.find(name);
  if (it == link_by_name_.end()) throw std::out_of_range("robot model " + name_ + " has no link '" + name + "'");
  return it->second;
}

int RobotModel::joint_index(const std::string& name) const {
  auto it = joint_by_name_.find(name);
  if (it == joint_by_name_.end()) throw std::out_of_range("robot model " + name_ + " has no joint '" + name + "'");
  return it->second;
}

std::optional<int> RobotModel::find_link(const std::string& name) const {
  auto it = link_by_name_.find(name);
  return it == link_by_name_.end() ? std::nullopt : std::optional<int>(it->second);
}

std::optional<int> RobotModel::find_joint(const std::string& name) const {
  auto it = joint_by_name_.find(name);
  return it == joint_by_name_.end() ? std::nullopt : std::optional<int>(it->second);
}

std::vector<std::string> RobotModel::variable_names() const {
  std::vector<std::string> names;
  for (int j : variables_) names.push_back(joints_[j].name);
  return names;
}

int RobotModel::variable_index(const std::string& joint_name) const {
  int v = joints_[joint_index(joint_name)].variable;
  if (v < 0) throw std::out_of_range("joint '" + joint_name + "' is not movable");
  return v;
}

void RobotModel::apply_mimic(JointVector<double>& q) const {
  for (int j : variables_)
    if (joints_[j].mimic_master >= 0) q[joints_[j].variable] = joint_position<double>(j, q);
}

JointVector<double> RobotModel::clamp_to_limits(const JointVector<double>& q) const {
  JointVector<double> out = q;
  for (size_t v = 0; v < variables_.size(); ++v) {
    const Joint& j = joints_[variables_[v]];
    out[v] = std::clamp(q[v], j.lower, j.upper);
  }
  return out;
}

std::string RobotModel::violated_limit(const JointVector<double>& q, double tolerance) const {
  for (size_t v = 0; v < variables_.size(); ++v) {
    const Joint& j = joints_[variables_[v]];
    if (q[v] < j.lower - tolerance || q[v] > j.upper + tolerance) return j.name;
  }
  return "";
}

Chain RobotModel::chain(const std::string& from_link, const std::string& to_link) const {
  return Chain(*this, link_index(from_link), link_index(to_link));
}

Pose3 RobotModel::link_pose(int link, const JointVector<double>& q) const {
  Pose3 t = Pose3::Identity();
  for (int l = link; links_[l].parent_joint >= 0; l = joints_[links_[l].parent_joint].parent_link) {
    int j = links_[l].parent_joint;
    t = joint_transform<double>(j, joint_position<double>(j, q)) * t;
  }
  return t;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::jacobian(const JointVector<double>& q, int link,
                                                              const Eigen::Vector3d& point_in_link, int base_link) const {
  Eigen::Matrix<double, 6, Eigen::Dynamic> J = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, num_variables());
  auto poses = link_poses<double>(q);
  Pose3 base_inv = poses[base_link].inverse();
  Eigen::Vector3d p = base_inv * (poses[link] * point_in_link);
  Chain c(*this, base_link, link);
  for (const auto& step : c.steps()) {
    const Joint& j = joints_[step.joint];
    if (!j.movable()) continue;
    Pose3 joint_frame = base_inv * poses[j.parent_link] * j.origin;  // axis frame (rotation about it keeps the axis)
    Eigen::Vector3d axis = joint_frame.linear() * j.axis;
    Eigen::Vector3d origin = joint_frame.translation();
    double scale = j.mimic_master >= 0 ? j.mimic_multiplier : 1.0;
    int var = j.mimic_master >= 0 ? joints_[j.mimic_master].variable : j.variable;
    // Crossed backwards, the joint turns the base side: the tip turns the opposite way.
    double sign = step.forward ? 1.0 : -1.0;
    Eigen::Matrix<double, 6, 1> col;
    if (j.type == JointType::revolute) col << axis.cross(p - origin), axis;
    else col << axis, Eigen::Vector3d::Zero();
    J.col(var) += sign * scale * col;
  }
  return J;
}

std::vector<std::pair<int, int>> RobotModel::adjacent_links() const {
  std::vector<std::pair<int, int>> out;
  for (const auto& j : joints_) out.emplace_back(j.parent_link, j.child_link);
  return out;
}

Chain::Chain(const RobotModel& model, int from_link, int to_link) : from_(from_link), to_(to_link) {
  auto path_to_root = [&](int link) {
    std::vector<int> joints;
    for (int l = link; model.links()[l].parent_joint >= 0; l = model.joints()[model.links()[l].parent_joint].parent_link)
      joints.push_back(model.links()[l].parent_joint);
    return joints;  // from link upwards
  };
  auto up = path_to_root(from_link);
  auto down = path_to_root(to_link);
  // Drop the common part above the lowest common ancestor.
  while (!up.empty() && !down.empty() && up.back() == down.back()) {
    up.pop_back();
    down.pop_back();
  }
  for (int j : up) steps_.push_back({j, false});
  for (auto it = down.rbegin(); it != down.rend(); ++it) steps_.push_back({*it, true});
}

std::vector<int> Chain::variables(const RobotModel& model) const {
  std::vector<int> vars;
  for (const auto& s : steps_) {
    const Joint& j = model.joints()[s.joint];
    if (!j.movable()) continue;
    int v = j.mimic_master >= 0 ? model.joints()[j.mimic_master].variable : j.variable;
    if (std::find(vars.begin(), vars.end(), v) == vars.end()) vars.push_back(v);
  }
  return vars;
}

}  // namespace humanav::robot

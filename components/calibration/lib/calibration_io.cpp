#include <humanav/calibration/calibration_io.hpp>

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <sstream>

namespace humanav::calibration {
namespace {

[[noreturn]] void fail(const std::string& message) { throw CalibrationFileError("calibration file: " + message); }

std::string path_of(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

void only_fields(const YAML::Node& map, const std::string& where, std::initializer_list<const char*> allowed) {
  if (!map.IsMap()) fail("'" + where + "' must be a map");
  for (const auto& entry : map) {
    const std::string key = entry.first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }))
      fail("unknown field '" + path_of(where, key) + "'");
  }
}

YAML::Node required(const YAML::Node& map, const std::string& key, const std::string& where) {
  YAML::Node node = map[key];
  if (!node) fail("missing field '" + path_of(where, key) + "'");
  return node;
}

double number(const YAML::Node& node, const std::string& field) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v)) fail("field '" + field + "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    fail("field '" + field + "' is not a number");
  }
}

std::string text(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) fail("field '" + field + "' must be a string");
  return node.as<std::string>();
}

Eigen::VectorXd numbers(const YAML::Node& node, const std::string& field, int size) {
  if (!node.IsSequence() || static_cast<int>(node.size()) != size)
    fail("field '" + field + "' must be a list of " + std::to_string(size) + " numbers");
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = number(node[i], field + "[" + std::to_string(i) + "]");
  return v;
}

camera::Intrinsics parse_intrinsics(const YAML::Node& node, const std::string& where) {
  only_fields(node, where, {"width", "height", "fx", "fy", "cx", "cy", "kappa"});
  camera::Intrinsics k;
  k.width = static_cast<int>(number(required(node, "width", where), where + ".width"));
  k.height = static_cast<int>(number(required(node, "height", where), where + ".height"));
  k.fx = number(required(node, "fx", where), where + ".fx");
  k.fy = number(required(node, "fy", where), where + ".fy");
  k.cx = number(required(node, "cx", where), where + ".cx");
  k.cy = number(required(node, "cy", where), where + ".cy");
  k.kappa = number(required(node, "kappa", where), where + ".kappa");
  if (k.width <= 0 || k.height <= 0) fail("field '" + where + ".width/height' must be positive");
  if (k.fx <= 0 || k.fy <= 0) fail("field '" + where + ".fx/fy' must be positive");
  return k;
}

void emit_intrinsics(YAML::Emitter& out, const camera::Intrinsics& k) {
  out << YAML::BeginMap;
  out << YAML::Key << "width" << YAML::Value << k.width << YAML::Key << "height" << YAML::Value << k.height;
  out << YAML::Key << "fx" << YAML::Value << k.fx << YAML::Key << "fy" << YAML::Value << k.fy;
  out << YAML::Key << "cx" << YAML::Value << k.cx << YAML::Key << "cy" << YAML::Value << k.cy;
  out << YAML::Key << "kappa" << YAML::Value << k.kappa;
  out << YAML::EndMap;
}

template <class Vector>
void emit_flow(YAML::Emitter& out, const Vector& v) {
  out << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) out << v[i];
  out << YAML::EndSeq;
}

YAML::Node load(const std::string& text) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(std::string("not valid YAML: ") + e.what());
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CalibrationFileError("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::string& path, const std::string& content) {
  std::ofstream out(path);
  if (!out) throw CalibrationFileError("cannot write " + path);
  out << content;
  if (!out) throw CalibrationFileError("cannot write " + path);
}

Pose3 parse_camera_pose(const YAML::Node& node) {
  only_fields(node, "camera_in_head", {"translation", "rotation_xyzw"});
  const Eigen::VectorXd t = numbers(required(node, "translation", "camera_in_head"), "camera_in_head.translation", 3);
  const Eigen::VectorXd q = numbers(required(node, "rotation_xyzw", "camera_in_head"), "camera_in_head.rotation_xyzw", 4);
  if (std::abs(q.norm() - 1.0) > 1e-6) fail("field 'camera_in_head.rotation_xyzw' is not a unit quaternion");
  Pose3 pose = Pose3::Identity();
  pose.linear() = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  pose.translation() = t;
  return pose;
}

std::vector<double> parse_joint_offsets(const YAML::Node& node, const CalibrationModel& model) {
  if (!node.IsMap()) fail("'joint_offsets' must be a map of joint name to offset");
  std::vector<double> offsets(model.joints().size(), 0.0);
  std::vector<bool> given(model.joints().size(), false);
  for (const auto& entry : node) {
    const std::string joint = entry.first.as<std::string>();
    auto j = model.calibrated_joint_index(joint);
    if (!j) {
      if (!model.robot().find_joint(joint)) fail("unknown joint '" + joint + "' (not in " + model.robot().name() + ")");
      std::string why = "not calibrated";
      for (const auto& x : model.excluded_joints())
        if (x.name == joint) why = x.reason;
      fail("joint '" + joint + "' has no offset parameter: " + why);
    }
    offsets[*j] = number(entry.second, "joint_offsets." + joint);
    given[*j] = true;
  }
  for (size_t j = 0; j < given.size(); ++j)
    if (!given[j]) fail("missing joint offset '" + model.joints()[j].name + "'");
  return offsets;
}

std::vector<Eigen::Vector3d> parse_markers(const YAML::Node& node, const CalibrationModel& model) {
  if (!node.IsMap()) fail("'markers' must be a map of end effector to marker");
  std::vector<Eigen::Vector3d> markers(model.end_effectors().size(), Eigen::Vector3d::Zero());
  std::vector<bool> given(markers.size(), false);
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    int e = -1;
    try {
      e = model.end_effector_index(name);
    } catch (const std::out_of_range&) {
      fail("unknown end effector '" + name + "' in markers");
    }
    const std::string where = "markers." + name;
    only_fields(entry.second, where, {"link", "position"});
    const std::string link = text(required(entry.second, "link", where), where + ".link");
    const std::string& expected = model.robot().links()[model.end_effectors()[e].eef_link].name;
    if (link != expected) fail("field '" + where + ".link' is '" + link + "', the robot model has '" + expected + "'");
    markers[e] = numbers(required(entry.second, "position", where), where + ".position", 3);
    given[e] = true;
  }
  for (size_t e = 0; e < given.size(); ++e)
    if (!given[e]) fail("missing marker of end effector '" + model.end_effectors()[e].name + "'");
  return markers;
}

void parse_covariance(const YAML::Node& node, const CalibrationModel& model, CalibrationRecord& record) {
  only_fields(node, "covariance", {"parameter_names", "values"});
  const YAML::Node names = required(node, "parameter_names", "covariance");
  if (!names.IsSequence()) fail("field 'covariance.parameter_names' must be a list");
  const auto known = model.parameter_names();
  for (const auto& n : names) {
    const std::string name = n.as<std::string>();
    if (std::find(known.begin(), known.end(), name) == known.end())
      fail("unknown parameter '" + name + "' in covariance.parameter_names");
    record.covariance_names.push_back(name);
  }
  const int size = static_cast<int>(record.covariance_names.size());
  const YAML::Node values = required(node, "values", "covariance");
  if (!values.IsSequence() || static_cast<int>(values.size()) != size)
    fail("field 'covariance.values' must have one row per parameter (" + std::to_string(size) + ")");
  record.covariance.resize(size, size);
  for (int r = 0; r < size; ++r)
    record.covariance.row(r) = numbers(values[r], "covariance.values[" + std::to_string(r) + "]", size).transpose();
}

}  // namespace

CalibrationRecord record_of(const CalibrationResult& result) {
  CalibrationRecord record;
  record.parameters = result.parameters;
  record.rmse_px = result.rmse_px;
  record.num_observations = static_cast<int>(result.used.size());
  if (result.covariance_valid) {
    record.covariance_names = result.parameter_names;
    record.covariance = result.covariance;
  }
  return record;
}

std::string calibration_to_yaml(const CalibrationModel& model, const CalibrationRecord& record) {
  const CalibrationParameters& p = record.parameters;
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::Comment("humanav whole-body calibration (thesis chapter 2)");
  out << YAML::BeginMap;
  out << YAML::Key << "robot_model" << YAML::Value << model.robot().name();
  out << YAML::Key << "camera" << YAML::Value << model.camera_link_name();
  out << YAML::Key << "reference_link" << YAML::Value << model.reference_link_name();
  out << YAML::Key << "intrinsics" << YAML::Value;
  emit_intrinsics(out, p.intrinsics);

  const Eigen::Quaterniond q(p.camera_in_reference.linear());
  const Eigen::Vector3d rpy = geometry::rpy_from_rotation(p.camera_in_reference.linear()) * 180.0 / M_PI;
  out << YAML::Key << "camera_in_head" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "translation" << YAML::Value;
  emit_flow(out, Eigen::Vector3d(p.camera_in_reference.translation()));
  out << YAML::Key << "rotation_xyzw" << YAML::Value;
  emit_flow(out, Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()));
  std::ostringstream comment;
  comment << "rpy (deg): " << rpy.x() << " " << rpy.y() << " " << rpy.z();
  out << YAML::Comment(comment.str()) << YAML::EndMap;

  out << YAML::Key << "joint_offsets" << YAML::Value << YAML::BeginMap;
  for (size_t j = 0; j < model.joints().size(); ++j)
    out << YAML::Key << model.joints()[j].name << YAML::Value << p.joint_offsets.at(j);
  out << YAML::EndMap;

  out << YAML::Key << "markers" << YAML::Value << YAML::BeginMap;
  for (size_t e = 0; e < model.end_effectors().size(); ++e) {
    const auto& eef = model.end_effectors()[e];
    out << YAML::Key << eef.name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "link" << YAML::Value << model.robot().links()[eef.eef_link].name;
    out << YAML::Key << "position" << YAML::Value;
    emit_flow(out, p.markers.at(e));
    out << YAML::EndMap;
  }
  out << YAML::EndMap;

  if (record.rmse_px >= 0) out << YAML::Key << "rmse_px" << YAML::Value << record.rmse_px;
  out << YAML::Key << "num_observations" << YAML::Value << record.num_observations;
  if (record.covariance.size() > 0) {
    out << YAML::Key << "covariance" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "parameter_names" << YAML::Value << YAML::Flow << record.covariance_names;
    out << YAML::Key << "values" << YAML::Value << YAML::BeginSeq;
    for (Eigen::Index r = 0; r < record.covariance.rows(); ++r) emit_flow(out, Eigen::VectorXd(record.covariance.row(r)));
    out << YAML::EndSeq << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

CalibrationRecord calibration_from_yaml(const std::string& yaml, const CalibrationModel& model) {
  const YAML::Node root = load(yaml);
  only_fields(root, "", {"robot_model", "camera", "reference_link", "intrinsics", "camera_in_head", "joint_offsets",
                         "markers", "rmse_px", "num_observations", "covariance"});
  auto expect = [&](const char* key, const std::string& wanted) {
    const std::string got = text(required(root, key, ""), key);
    if (got != wanted) fail("field '" + std::string(key) + "' is '" + got + "', the robot model has '" + wanted + "'");
  };
  expect("robot_model", model.robot().name());
  expect("camera", model.camera_link_name());
  expect("reference_link", model.reference_link_name());

  CalibrationRecord record;
  record.parameters.intrinsics = parse_intrinsics(required(root, "intrinsics", ""), "intrinsics");
  record.parameters.camera_in_reference = parse_camera_pose(required(root, "camera_in_head", ""));
  record.parameters.joint_offsets = parse_joint_offsets(required(root, "joint_offsets", ""), model);
  record.parameters.markers = parse_markers(required(root, "markers", ""), model);
  if (root["rmse_px"]) record.rmse_px = number(root["rmse_px"], "rmse_px");
  if (root["num_observations"]) record.num_observations = static_cast<int>(number(root["num_observations"], "num_observations"));
  if (root["covariance"]) parse_covariance(root["covariance"], model, record);
  return record;
}

void write_calibration_yaml(const std::string& path, const CalibrationModel& model, const CalibrationRecord& record) {
  write_file(path, calibration_to_yaml(model, record));
}

CalibrationRecord read_calibration_yaml(const std::string& path, const CalibrationModel& model) {
  return calibration_from_yaml(read_file(path), model);
}

std::string intrinsics_to_yaml(const CameraCalibrationResult& result) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);
  out << YAML::Comment("humanav camera intrinsics, pinhole + radial kappa (thesis A.10/A.11)");
  out << YAML::BeginMap;
  out << YAML::Key << "camera_intrinsics" << YAML::Value;
  emit_intrinsics(out, result.intrinsics);
  out << YAML::Key << "rmse_px" << YAML::Value << result.rmse_px;
  out << YAML::Key << "images_used" << YAML::Value << static_cast<int>(result.used_views.size());
  if (result.covariance_valid) {
    out << YAML::Key << "stddev" << YAML::Value << YAML::BeginMap;
    const char* names[] = {"fx", "fy", "cx", "cy", "kappa"};
    for (int i = 0; i < 5; ++i) out << YAML::Key << names[i] << YAML::Value << std::sqrt(result.covariance(i, i));
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void write_intrinsics_yaml(const std::string& path, const CameraCalibrationResult& result) {
  write_file(path, intrinsics_to_yaml(result));
}

camera::Intrinsics intrinsics_from_yaml(const std::string& yaml) {
  const YAML::Node root = load(yaml);
  if (!root.IsMap()) fail("expected a map");
  if (root["camera_intrinsics"]) return parse_intrinsics(root["camera_intrinsics"], "camera_intrinsics");
  if (root["intrinsics"]) return parse_intrinsics(root["intrinsics"], "intrinsics");
  fail("missing field 'camera_intrinsics'");
}

camera::Intrinsics read_intrinsics_yaml(const std::string& path) { return intrinsics_from_yaml(read_file(path)); }

}  // namespace humanav::calibration

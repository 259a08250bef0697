// depth_odometry: drift-corrected torso pose from GICP between combined depth clouds (thesis 5.1).
// In:  rgbd/points, joints/state, odometry, control/walk_status, robot/calibration.
// Out: depth_odometry/pose (Odometry, frame "odom", child "torso"): one sample per combined
//      cloud, stamped with its reference stamp (the newer view's). Between samples a consumer
//      carries the pose forward with odometry (robot::MapPoseTracker). docs/depth_odometry.md.
#include <humanav/depth_odometry/depth_odometry.hpp>
#include <humanav/depth_odometry/view_inputs.hpp>
#include <humanav/depth_odometry/view_params.hpp>
#include <humanav/msg/cloud.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/pcl.hpp>
#include <humanav/runtime/calibration_listener.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

namespace {

using humanav::runtime::Component;
namespace dds = humanav::dds;
namespace dodo = humanav::depth_odometry;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

dodo::DepthOdometryOptions read_options(humanav::runtime::Params& p) {
  dodo::DepthOdometryOptions o;
  o.views = dodo::read_view_options(p);
  auto& a = o.aligner;
  a.remove_ground = p.get("gicp.remove_ground", a.remove_ground, "remove the ground plane before GICP (thesis 5.1)");
  a.voxel_size = p.get_in_range("gicp.voxel_size", a.voxel_size, 0.0, 0.5, "m, voxel grid thinning (0: none)");
  a.max_points = static_cast<size_t>(p.get_in_range("gicp.max_points", static_cast<int>(a.max_points), 0, 1000000,
                                                    "after thinning at most this many points, drawn at random (0: all)"));
  a.k_correspondences = p.get_in_range("gicp.k_correspondences", a.k_correspondences, 5, 100, "neighbours per covariance");
  a.max_correspondence_distance = p.get_in_range("gicp.max_correspondence_distance", a.max_correspondence_distance, 0.005, 1.0, "m");
  a.retry_correspondence_distance = p.get_in_range("gicp.retry_correspondence_distance", a.retry_correspondence_distance, 0.0, 1.0,
                                                   "m: a failed alignment runs again from this wide basin (0: no retry)");
  a.max_iterations = p.get_in_range("gicp.max_iterations", a.max_iterations, 1, 500, "GICP iterations");
  a.transformation_epsilon = p.get_in_range("gicp.transformation_epsilon", a.transformation_epsilon, 1e-9, 0.01,
                                             "m: GICP stops once an iteration moves the translation less (and the rotation less than 2e-4)");
  a.min_points = static_cast<size_t>(p.get_in_range("gicp.min_points", static_cast<int>(a.min_points), 20, 1000000,
                                                    "fewer points after filtering: fall back to odometry"));
  a.inlier_distance = p.get_in_range("gicp.inlier_distance", a.inlier_distance, 0.001, 0.5, "m, an aligned point this close overlaps");
  a.min_overlap = p.get_in_range("gicp.min_overlap", a.min_overlap, 0.0, 1.0, "fraction of overlapping points, less: fall back to odometry");
  a.max_inlier_rms = p.get_in_range("gicp.max_inlier_rms", a.max_inlier_rms, 0.0001, 0.5, "m, worse: fall back to odometry");
  a.noise_reference_range = p.get_in_range("gicp.noise_reference_range", a.noise_reference_range, 0.0, 10.0,
                                           "m, farther points' distances count in units of (d / this)^2 (0: off)");
  a.degeneracy_ratio = p.get_in_range("gicp.degeneracy_ratio", a.degeneracy_ratio, 0.0, 0.99,
                                       "directions with less information than this x the largest keep odometry (0: off)");
  a.estimate_tilt = p.get("gicp.estimate_tilt", a.estimate_tilt,
                          "GICP estimates roll and pitch (false: x, y, z, yaw only, the floor levels the guess first)");
  o.model_clouds = p.get_in_range("model_clouds", o.model_clouds, 1, 20,
                                  "clouds in the target model (1: the previous cloud only, thesis 5.1)");
  o.level_with_floor = p.get("level_with_floor", o.level_with_floor, "rotate the estimate so that the floor found is level");
  o.match_view_pitch = p.get("match_view_pitch", o.match_view_pitch,
                             "a raised cloud's target also holds the newest earlier cloud at its head pitch");
  o.align_stop_pairs = p.get("align_stop_pairs", o.align_stop_pairs,
                             "a stop's second pair at another pitch: both pairs aligned as one to the last such stop's");
  o.tilt_from_floor = p.get("tilt_from_floor", o.tilt_from_floor,
                            "where the robot's floor is found, level the guess and let GICP solve x, y, z and yaw only");
  o.hold_floor_height = p.get("hold_floor_height", o.hold_floor_height,
                              "keep the robot on the previous stop's floor when the floor under it changed by at most max_floor_change");
  o.max_floor_change = p.get_in_range("max_floor_change", o.max_floor_change, 0.0, 0.05,
                                      "m per stop: a larger change of the floor under the robot is a new surface (a step)");
  o.min_floor_points = static_cast<size_t>(p.get_in_range("min_floor_points", static_cast<int>(o.min_floor_points), 0, 200000,
                                                          "ground plane inliers needed to level and hold the floor"));
  o.max_jump_translation = p.get_in_range("max_jump_translation", o.max_jump_translation, 0.001, 1.0,
                                          "m, a larger correction falls back to odometry");
  o.max_jump_rotation = M_PI / 180 * p.get_in_range("max_jump_rotation_deg", o.max_jump_rotation * 180 / M_PI, 0.01, 45.0,
                                                    "deg, a larger correction falls back to odometry");
  o.max_jump_share_of_motion = p.get_in_range("max_jump_share_of_motion", o.max_jump_share_of_motion, 0.0, 1.0,
                                              "the jump bounds grow by this share of odometry's motion since the previous cloud (slip)");
  o.reanchor_stops = p.get_in_range("reanchor_stops", o.reanchor_stops, 0, 100,
                                    "clouds after a fallback also aligned to the last cloud placed before it (0: off)");
  auto& e = o.height_edges;
  e.enabled = p.get("height_edges.enabled", e.enabled, "take x, y and yaw that GICP left free from the height images' edges");
  e.resolution = p.get_in_range("height_edges.resolution", e.resolution, 0.002, 0.05, "m per height image cell");
  e.min_correlation = p.get_in_range("height_edges.min_correlation", e.min_correlation, 0.1, 0.999,
                                     "ECC correlation a refinement needs");
  e.min_alignment_information = p.get_in_range("height_edges.min_alignment_information", e.min_alignment_information, 0.0, 1e5,
                                               "GICP planar information below which a direction is free");
  return o;
}

struct DepthOdometryNode {
  explicit DepthOdometryNode(Component& c)
      : component(c),
        nominal(humanav::robot::RobotModel::nao()),
        estimator(nominal, checked(read_options(c.params()))),
        calibration(c, nominal, [this](const humanav::robot::CalibratedRobot& r, const msg::CalibrationSummary&) { estimator.set_robot(r); }),
        inputs(c, nominal, estimator, [this](const humanav_msg_Odometry& m) { stance_foot = m.stance_foot; }),
        cloud(c.participant(), topics::rgbd_points),
        pose_out(c.participant(), topics::depth_odometry_pose) {
    auto& loop = c.loop();
    loop.on_data(cloud, [this](const humanav_msg_PointCloud& m, const dds_sample_info_t&) { on_cloud(m); });
    const auto& v = estimator.options().views;
    c.log().info("combining views at head yaw +-{:.1f} deg after {:.1f} s standing; GICP voxel {} m, ground removal {}",
                 v.view_yaw * 180 / M_PI, v.settle_s, estimator.options().aligner.voxel_size,
                 estimator.options().aligner.remove_ground ? "on" : "off");
  }

  static dodo::DepthOdometryOptions checked(dodo::DepthOdometryOptions o) {
    if (auto why = dodo::validate(o); !why.empty()) throw humanav::runtime::ParamError("depth_odometry", why);
    return o;
  }

  void on_cloud(const humanav_msg_PointCloud& m) {
    if (auto why = msg::validate_cloud(m); !why.empty()) return component.reject(topics::rgbd_points.name, why);
    const auto points = msg::to_pcl(m);
    auto out = estimator.add_cloud(m.header.stamp_ns, std::string(msg::view(m.header.frame_id)), *points);
    if (!out.error.empty()) return component.reject(topics::rgbd_points.name, out.error);
    component.count_in();
    if (!out.step) {
      if (out.not_used != last_not_used) component.log().debug("cloud not used: {}", out.not_used);
      last_not_used = out.not_used;
      return;
    }
    report(*out.step);
    publish(*out.step);
  }

  void report(const dodo::OdometryStep& s) {
    const auto p = s.estimate.translation();
    if (!s.edge_refinement.isZero())
      component.log().info("height edges ({} cells, correlation {:.3f}) moved the estimate by ({:+.1f}, {:+.1f}) mm, {:+.2f} deg",
                           s.edges.edge_cells, s.edges.correlation, 1e3 * s.edge_refinement.x(), 1e3 * s.edge_refinement.y(),
                           s.edge_refinement.z() * 180 / M_PI);
    if (s.reanchored)
      component.log().info("re-anchored: aligned to the last cloud before a fallback, which turned the chain's estimate by {:+.2f} deg",
                           s.reanchor_yaw * 180 / M_PI);
    else if (!s.reanchor_failure.empty())
      component.log().info("not re-anchored to the last cloud before a fallback: {}", s.reanchor_failure);
    if (s.first)
      component.log().info("first combined cloud ({} points) anchors the corrected frame at ({:.3f}, {:.3f})", s.points, p.x(), p.y());
    else if (s.same_place)
      component.log().info("views again where the last stop was{}, torso ({:.3f}, {:.3f}){}",
                           s.pair_aligned ? ": both pairs aligned as one to the last stop's" : ": its correction holds", p.x(), p.y(),
                           s.pitch_target ? "; kept as the target for the next cloud at this head pitch" : "");
    if (!s.pair_failure.empty()) component.log().warn("both pairs of this stop not aligned as one: {}", s.pair_failure);
    else if (!s.fallback.empty())
      component.log().warn("alignment not used, odometry for this step: {} (levelled {:.2f} deg, floor held {:+.1f} mm)", s.fallback,
                           s.levelled * 180 / M_PI, 1e3 * s.floor_held);
    else
      component.log().info("aligned {} points ({} ground removed) to {} points of the last {} clouds{} in {:.0f} ms, {:.0f} % overlap, "
                           "{} of 4 directions (x, y, z, yaw) unconstrained (odometry kept): torso ({:.3f}, {:.3f}) yaw {:.1f} deg, correction z {:+.1f} mm, levelled {:.2f} deg, floor held {:+.1f} mm",
                           s.aligned_points, s.ground_points, s.model_points, s.model_clouds,
                           s.alignment.retried ? " (wide-basin retry)" : "", 1e3 * (s.alignment.seconds + s.prepare_seconds), 100 * s.alignment.overlap,
                           s.alignment.degenerate_directions, p.x(), p.y(), humanav::geometry::yaw_of(s.estimate) * 180 / M_PI,
                           1e3 * s.correction.translation().z(), s.levelled * 180 / M_PI, 1e3 * s.floor_held);
  }

  void publish(const dodo::OdometryStep& s) {
    msg::Owned<humanav_msg_Odometry> m;
    m->header.stamp_ns = s.stamp_ns;
    m->header.seq = seq++;
    msg::assign(m->header.frame_id, "odom");
    msg::assign(m->child_frame_id, "torso");
    m->pose = msg::to_pose_msg(s.estimate);
    m->stance_foot_pose = msg::to_pose_msg(s.stance_sole);
    m->stance_foot = stance_foot;   // the robot stands: the odometry's current stance foot
    pose_out.write(*m, s.stamp_ns);
    component.count_out();
  }

  Component& component;
  humanav::robot::RobotModel nominal;
  dodo::DepthOdometry estimator;
  humanav::runtime::CalibrationListener calibration;
  dodo::ViewInputs<dodo::DepthOdometry> inputs;
  std::string last_not_used;
  uint32_t seq = 0;
  humanav_msg_Foot stance_foot = humanav_msg_FOOT_RIGHT;
  dds::Reader<humanav_msg_PointCloud> cloud;
  dds::Writer<humanav_msg_Odometry> pose_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "depth_odometry", [](Component& c) { c.emplace<DepthOdometryNode>(c); });
}

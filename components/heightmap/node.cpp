// heightmap: the Kalman heightmap of thesis 5.2 from the combined depth clouds (two head views
// per stop, 5.5), placed with the drift-corrected pose of depth_odometry.
// In:  rgbd/points, joints/state, odometry, control/walk_status, depth_odometry/pose, robot/calibration.
// Out: map/heightmap (latched, frame "odom"), after every integrated combined cloud.
// Parameters and design: docs/depth_odometry.md.
#include <humanav/depth_odometry/view_inputs.hpp>
#include <humanav/depth_odometry/view_params.hpp>
#include <humanav/heightmap/heightmap_builder.hpp>
#include <humanav/msg/cloud.hpp>
#include <humanav/msg/eigen.hpp>
#include <humanav/msg/heightmap.hpp>
#include <humanav/msg/pcl.hpp>
#include <humanav/runtime/calibration_listener.hpp>
#include <humanav/runtime/component.hpp>
#include <humanav/topics.hpp>

namespace {

using humanav::runtime::Component;
namespace dds = humanav::dds;
namespace hm = humanav::heightmap;
namespace msg = humanav::msg;
namespace topics = humanav::topics;

hm::HeightmapOptions read_options(humanav::runtime::Params& p) {
  hm::HeightmapOptions o;
  o.views = humanav::depth_odometry::read_view_options(p);
  auto& f = o.filter;
  f.resolution = p.get_in_range("resolution", f.resolution, 0.001, 1.0, "m per cell (thesis 5.5.1: 4 mm)");
  f.sigma_per_square_metre = p.get_in_range("sigma_per_square_metre", f.sigma_per_square_metre, 1e-6, 1.0,
                                            "sigma_z = k d^2 (Khoshelham and Oude Elberink: 1.425e-3)");
  f.drift_per_metre = p.get_in_range("drift_per_metre", f.drift_per_metre, 0.0, 1.0,
                                     "m of pose drift per metre walked: old cells' variance grows by it (0: off)");
  f.surface_gap = p.get_in_range("surface_gap", f.surface_gap, 0.0, 1.0,
                                 "m: a measurement this far from a cell's height is another surface; the higher is kept (0: off)");
  f.free_space_band = p.get_in_range("free_space_band", f.free_space_band, 0.0, 1.0,
                                     "m: a ray passing less than this (and more than free_space_margin) under a cell's surface clears it (0: off)");
  f.free_space_margin = p.get_in_range("free_space_margin", f.free_space_margin, 0.001, 1.0,
                                       "m: how far under a cell's surface a ray must pass to clear it");
  const auto limit = p.get("limit", std::vector<double>{f.limit[0], f.limit[1], f.limit[2], f.limit[3]},
                           "[xmin, ymin, xmax, ymax] m the map may grow to (0.75 MB per m^2 at 4 mm)");
  if (limit.size() != 4) throw humanav::runtime::ParamError("limit", "needs four numbers [xmin, ymin, xmax, ymax]");
  f.limit = {limit[0], limit[1], limit[2], limit[3]};
  o.estimate_wait_s = p.get_in_range("estimate_wait_s", o.estimate_wait_s, 0.0, 60.0,
                                     "sim s a combined cloud waits for its depth_odometry/pose");
  o.use_estimates = p.get("use_estimates", o.use_estimates, "place clouds with depth_odometry/pose (false: odometry alone)");
  o.floor_max_range = p.get_in_range("floor_max_range", o.floor_max_range, 0.0, 10.0,
                                     "m: floor (within floor_band of the stance sole) farther than this is not mapped (0: off)");
  o.floor_band = p.get_in_range("floor_band", o.floor_band, 0.0, 0.5, "m about the stance sole's height that counts as floor");
  if (auto why = hm::validate(o); !why.empty()) throw humanav::runtime::ParamError("heightmap", why);
  return o;
}

struct HeightmapNode {
  explicit HeightmapNode(Component& c)
      : component(c),
        nominal(humanav::robot::RobotModel::nao()),
        options(read_options(c.params())),
        builder(nominal, options),
        calibration(c, nominal, [this](const humanav::robot::CalibratedRobot& r, const msg::CalibrationSummary&) { builder.set_robot(r); }),
        // a cloud that waited long enough for its estimate goes in with the next odometry
        inputs(c, nominal, builder, [this](const humanav_msg_Odometry&) { integrate(); }),
        cloud(c.participant(), topics::rgbd_points),
        estimates(c.participant(), topics::depth_odometry_pose),
        map_out(c.participant(), topics::map_heightmap) {
    auto& loop = c.loop();
    loop.on_data(estimates, [this](const humanav_msg_Odometry& m, const dds_sample_info_t&) { on_estimate(m); });
    loop.on_data(cloud, [this](const humanav_msg_PointCloud& m, const dds_sample_info_t&) { on_cloud(m); });
    const auto& f = builder.filter().options();
    c.log().info("heightmap at {} m within [{}, {}] x [{}, {}] m; clouds placed by {}", f.resolution, f.limit[0], f.limit[2],
                 f.limit[1], f.limit[3], options.use_estimates ? "depth_odometry/pose" : "odometry");
  }

  void on_estimate(const humanav_msg_Odometry& m) {
    if (msg::view(m.header.frame_id) != "odom")
      return component.reject(topics::depth_odometry_pose.name, "frame_id '" + std::string(msg::view(m.header.frame_id)) + "' is not 'odom'");
    if (!msg::is_valid(m.pose)) return component.reject(topics::depth_odometry_pose.name, "pose is not finite or its quaternion not unit");
    if (auto why = builder.add_estimate(m.header.stamp_ns, msg::to_pose3(m.pose)); !why.empty())
      return component.reject(topics::depth_odometry_pose.name, why);
    component.count_in();
    integrate();
  }

  void on_cloud(const humanav_msg_PointCloud& m) {
    if (auto why = msg::validate_cloud(m); !why.empty()) return component.reject(topics::rgbd_points.name, why);
    const auto points = msg::to_pcl(m);
    auto r = builder.add_cloud(m.header.stamp_ns, std::string(msg::view(m.header.frame_id)), *points);
    if (!r.error.empty()) return component.reject(topics::rgbd_points.name, r.error);
    component.count_in();
    integrate();
  }

  void integrate() {
    for (const auto& u : builder.process()) {
      if (!u.note.empty()) component.log().warn("cloud at {:.3f} s: {}", 1e-9 * u.stamp_ns, u.note);
      const auto& i = u.insert;
      component.log().info("integrated {} of {} points into {} cells ({} new, {} outside the limit, {} cleared by free space, "
                           "{} far floor points left out) in {:.1f} ms",
                           i.used, i.points, i.cells_updated, i.cells_new, i.outside_limit, i.cells_cleared, u.far_floor_points,
                           1e3 * i.seconds);
      publish(u.stamp_ns);
    }
  }

  void publish(int64_t stamp) {
    const auto& g = builder.filter().grid();
    // Never send what a reader would refuse (a known cell without a finite positive variance).
    if (auto why = msg::validate_height_grid(g); !why.empty()) return component.log().error("heightmap not published: {}", why);
    msg::to_heightmap_msg(g, *map);
    map->header.stamp_ns = stamp;
    map->header.seq = seq++;
    msg::assign(map->header.frame_id, "odom");
    map_out.write(*map, stamp);
    component.count_out();
  }

  Component& component;
  humanav::robot::RobotModel nominal;
  hm::HeightmapOptions options;
  hm::HeightmapBuilder builder;
  humanav::runtime::CalibrationListener calibration;
  humanav::depth_odometry::ViewInputs<hm::HeightmapBuilder> inputs;
  uint32_t seq = 0;
  msg::Owned<humanav_msg_Heightmap> map;
  dds::Reader<humanav_msg_PointCloud> cloud;
  dds::Reader<humanav_msg_Odometry> estimates;
  dds::Writer<humanav_msg_Heightmap> map_out;
};

}  // namespace

int main(int argc, char** argv) {
  return humanav::runtime::run_component(argc, argv, "heightmap", [](Component& c) { c.emplace<HeightmapNode>(c); });
}

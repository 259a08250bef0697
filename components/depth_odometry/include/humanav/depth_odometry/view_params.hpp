#pragma once
// ViewOptions from a component's parameters (views.*), shared by the depth_odometry and
// heightmap nodes so that both form the same combined clouds. Header-only: nodes link
// humanav_runtime, the libraries do not.

#include <humanav/depth_odometry/view_collector.hpp>
#include <humanav/runtime/params.hpp>

namespace humanav::depth_odometry {

inline ViewOptions read_view_options(runtime::Params& p) {
  constexpr double deg = M_PI / 180;
  ViewOptions o;
  o.view_yaw = deg * p.get_in_range("views.yaw_deg", o.view_yaw / deg, 1.0, 80.0, "head yaw of the two views, +-(thesis 5.5: 17)");
  o.yaw_tolerance = deg * p.get_in_range("views.yaw_tolerance_deg", o.yaw_tolerance / deg, 0.1, 30.0, "a view's head yaw within this");
  o.max_centre_yaw = deg * p.get_in_range("views.max_centre_yaw_deg", o.max_centre_yaw / deg, 0.0, 90.0,
                                          "the two views' centre may turn this far (toward unknown terrain)");
  o.settle_s = p.get_in_range("views.settle_s", o.settle_s, 0.0, 4.0, "torso still this long before a view counts (thesis 5.5: 0.5)");
  o.head_still_s = p.get_in_range("views.head_still_s", o.head_still_s, 0.0, 4.0, "head joints still this long");
  o.still_translation = p.get_in_range("views.still_translation", o.still_translation, 1e-4, 0.1, "m the torso may move and stand");
  o.still_rotation = deg * p.get_in_range("views.still_rotation_deg", o.still_rotation / deg, 0.01, 10.0, "deg the torso may turn and stand");
  o.min_range = p.get_in_range("views.min_range", o.min_range, 0.0, 10.0, "m, nearer points are dropped");
  o.max_range = p.get_in_range("views.max_range", o.max_range, 0.1, 20.0, "m, farther points are dropped");
  return o;
}

}  // namespace humanav::depth_odometry

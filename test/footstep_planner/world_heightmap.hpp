#pragma once
// The heightmap a perfect sensor would build of a simulator world (thesis 5.2: the highest
// surface per cell): every solid of every object rasterised from above over a window of the
// world. For planner tests and benchmarks on the scenario worlds (components/sim/worlds), e.g.
// the clutter course's narrow passage. Header-only: used by test_footstep_planner and
// humanav_bench_footsteps.

#include <humanav/footstep_planner/terrain.hpp>
#include <humanav/sim/scene.hpp>
#include <humanav/sim/scene_geometry.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace humanav::footstep_planner::worlds {

/// World `name` (components/sim/worlds) over [x0, x1] x [y0, y1] at `resolution`: per cell the
/// top of the highest solid above its centre (0 where there is none).
inline TerrainMap world_heightmap(const std::string& name, double x0, double y0, double x1, double y1, double resolution) {
  const sim::Scene scene = sim::load_scene(sim::world_path(name));
  sim::SceneGeometry geometry(scene);
  geometry.update(0.0);
  TerrainMap map = TerrainMap::flat(x1 - x0, y1 - y0, resolution, x0, y0);
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = 0; ix < map.width; ++ix)
      map.at(ix, iy) = static_cast<float>(std::max(0.0, geometry.top_height(map.centre_x(ix), map.centre_y(iy)).value_or(0.0)));
  return map;
}

/// The clutter course's narrow passage (x 4.4-4.7, centred on y = 1) over x 3.5-5.5, y 0.4-1.6,
/// with the slot widened to `width` where that is more than the world's 0.30 m.
inline TerrainMap clutter_passage_map(double width, double resolution = 0.004) {
  TerrainMap map = world_heightmap("clutter_course", 3.5, 0.4, 5.5, 1.6, resolution);
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = 0; ix < map.width; ++ix)
      if (std::abs(map.centre_y(iy) - 1.0) < 0.5 * width && map.centre_x(ix) > 4.3 && map.centre_x(ix) < 4.8) map.at(ix, iy) = 0;
  return map;
}

/// The same passage narrowed at arm height to `width` (< the world's 0.30 m): the arm boxes
/// (x 4.4-4.7, top 0.40 m) reach to within width / 2 of y = 1; the foot-level gap stays.
inline TerrainMap clutter_passage_map_narrowed(double width, double resolution = 0.004) {
  TerrainMap map = clutter_passage_map(0.0, resolution);
  for (int iy = 0; iy < map.height; ++iy)
    for (int ix = 0; ix < map.width; ++ix) {
      const double x = map.centre_x(ix), dy = std::abs(map.centre_y(iy) - 1.0);
      if (x > 4.4 && x < 4.7 && dy >= 0.5 * width && dy < 0.15) map.at(ix, iy) = std::max(map.at(ix, iy), 0.40f);
    }
  return map;
}

}  // namespace humanav::footstep_planner::worlds

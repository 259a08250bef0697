#pragma once
// Builds the inverse heightmaps (thesis 5.3.3) by animating the robot model: the simulator's
// walking engine (the same controller that executes the plans, docs/walking.md) runs each action
// with the exact robot on flat ground (a platform for step-onto / step-down), and every link's
// collision shapes (common/robot, URDF) are swept through its configurations tick by tick.
//
// Planar and T steps start wherever the previous step left the swing foot; the IHM of an action
// in a Context is the minimum over every predecessor that produces that context, so the check
// holds whichever of them came before. Step-over / onto / down always start from the T posture.

#include <humanav/footstep_planner/ihm.hpp>

#include <functional>
#include <string>

namespace humanav::footstep_planner {

struct IhmGeneratorOptions {
  double resolution = 0.004;    // m, the heightmap's (thesis 5.5.1)
  double dt = 0.01;             // s between swept configurations
  double point_spacing = 0.003; // m between surface samples of the collision shapes
  double mask_grow = 0.008;     // m around the resting feet left to the footprint checks
  int safety_cells = 2;         // min-filter radius: the planner's discretisation moves feet by <= 7 mm
  double extent_min_x = -0.45, extent_max_x = 0.55, extent_min_y = -0.45, extent_max_y = 0.6;
};

/// One IHM per (action, context or height bin) for a right stance sole, plus the standing posture.
/// `progress` (optional) is told about each animated action. Throws on an engine rejection.
IhmSet generate_ihms(const ActionSet& actions, const IhmGeneratorOptions& options = {},
                     const std::function<void(const std::string&)>& progress = {});

/// A hash of what the IHMs are animated from: the options and the walking engine's motion of
/// every action (swing sole and torso at 16 instants of each, 0.1 mm / 1e-4 rad). A change of the
/// gait (components/sim) changes it, so a cache generated before is regenerated, not trusted.
uint64_t motion_fingerprint(const IhmGeneratorOptions& options = {});

/// Loads `cache_path` if it holds IHMs (same format version and motion_fingerprint), else
/// generates and writes them there (an empty path: generate in memory). `note` says which happened.
/// Always for the full action set ActionSet::nao() (a planar-only set uses its first 12).
IhmSet load_or_generate_ihms(const std::string& cache_path, std::string* note = nullptr,
                             const IhmGeneratorOptions& options = {});

/// The default cache file: $HUMANAV_IHM_CACHE, else <repo>/bench-results/cache/ihm_v3.bin when
/// HUMANAV_SOURCE_DIR is set, else empty (no cache).
std::string default_ihm_cache_path();

}  // namespace humanav::footstep_planner

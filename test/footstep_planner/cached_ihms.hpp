#pragma once
// The inverse heightmaps of the Nao's actions, generated once per test binary (or read from the
// disk cache that humanav_fsp_generate_ihms and the node share).
#include <humanav/footstep_planner/ihm_generator.hpp>

namespace humanav::footstep_planner::testing {

inline const IhmSet& ihms() {
  static const IhmSet set = load_or_generate_ihms(default_ihm_cache_path());
  return set;
}

}  // namespace humanav::footstep_planner::testing

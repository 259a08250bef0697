#pragma once
// A planning problem written down so that a failure seen on the robot (or in a scenario run) can
// be replayed offline with humanav_fsp_plan_on_dump: the planning map (common/grid height dump)
// and a text file with the start, the goal and every option the node set.

#include <humanav/footstep_planner/planner.hpp>

#include <optional>
#include <string>

namespace humanav::footstep_planner {

struct PlanningProblem {
  Pose2 start, goal;              // robot centre, map frame
  std::optional<StandingFeet> feet;   // feet apart: where they stand (planner.hpp)
  PlannerOptions options;         // goal tolerances included
  double level_tolerance = 0.004; // ActionSet::Options::level_tolerance
  std::string outcome;            // what the planner said (status: reason); informational
};

/// Writes `<base>_map.bin` (the map) and `<base>_problem.txt`; false and `error` on failure.
bool write_problem(const std::string& base, const TerrainMap& map, const PlanningProblem& problem,
                   std::string* error = nullptr);
/// Reads a `_problem.txt` file; options not named in it keep their defaults.
std::optional<PlanningProblem> read_problem(const std::string& path, std::string* error = nullptr);

}  // namespace humanav::footstep_planner

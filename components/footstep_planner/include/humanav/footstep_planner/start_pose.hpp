#pragma once
// Where a plan starts when the map refuses the robot's own stance. The robot does stand there, so
// a start the footprint checks reject (a sole over a bar's edge, 5.3.2) means that the heightmap
// and the pose estimate disagree by their errors (a few cm after GICP drift correction, 5.1).
// With the soles' measured height the map under the feet is set to where they stand
// (with_ground_under_feet); without it, or when the standing body still collides with that map
// (standing within the inverse heightmap's safety cells of a passage's wall), planning from the
// nearest stance the map accepts is the best guess (the executor aims the first step from the
// measured sole anyway).

#include <humanav/footstep_planner/planner.hpp>

#include <optional>

namespace humanav::footstep_planner {

struct StartShift {
  Pose2 centre;          // where the plan starts (robot centre, same heading)
  double distance = 0;   // m from the estimated centre
};

/// The nearest centre within `max_shift` of `centre` (same heading, on a `step` grid) where the
/// robot can stand on `map` (FootstepPlanner::standing_problem); `centre` itself when it can;
/// nullopt when nowhere within max_shift. The planner also asks it whether a goal region (its
/// position tolerance) holds a stance at all.
std::optional<StartShift> nearest_standable_centre(const FootstepPlanner& planner, const TerrainMap& map,
                                                  const Pose2& centre, double max_shift, double step = 0.005);

/// The map with the ground under the standing robot's feet where the feet are: the robot stands
/// on `feet` (FootstepPlanner::side_by_side of its centre, or where feet apart stand), its soles
/// measured at `measured_z` (the corrected pose), so the cells under both soles (grown by the footprint margin) take the
/// map's height there nearest measured_z. The feet occupy that space; relief the map shows there
/// is its error (a riser or bar edge mapped a centimetre off; the feet also hide the floor). A
/// plan from a shifted start instead begins with a step the feet cannot make from where they are.
TerrainMap with_ground_under_feet(const FootstepPlanner& planner, const TerrainMap& map,
                                  const StandingFeet& feet, double measured_z);

}  // namespace humanav::footstep_planner

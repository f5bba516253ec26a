#pragma once
/// @file
/// @brief An independent check of a footstep plan against the terrain and the step limits.
/// It uses only terrain_io geometry and plain arithmetic, none of the planner's code path.

#include <string>
#include <vector>

#include "footstep_planner/footstep_plan.h"
#include "footstep_planner/planner_options.h"
#include "terrain_io/terrain.h"

namespace footstep_planner {

/// Every violated rule, one message each (empty = valid): steps[0] is the start; every foot lies in
/// its named stone; exactly one foot moves per step (the other stays put) and the `moved` tag says
/// which; the swing foot moves at most `step` in x and y; after each step |dx|, |dy| between the
/// feet are within the sprawl; the left-right margin and the minimum separation if set; the swing
/// foot lands on another stone unless max_visits > 1; the last stance has both feet in the goal;
/// with the `steps` cost, the cost equals the number of steps.
std::vector<std::string> ValidatePlan(const terrain_io::Terrain& terrain, const FootstepPlan& plan,
                                      const PlannerOptions& options, double tol = 1e-6);

}  // namespace footstep_planner

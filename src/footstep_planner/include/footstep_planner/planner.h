#pragma once
/// @file
/// @brief PlanFootsteps: terrain + options -> footstep plan, through gcs_core.

#include "footstep_planner/footstep_plan.h"
#include "footstep_planner/planner_options.h"
#include "terrain_io/terrain.h"

namespace footstep_planner {

/// Plans the front feet from terrain.start until both stand in terrain.goal.
/// @throws std::invalid_argument for bad options; solver outcomes are in the plan's status
/// (kInfeasible: no plan exists within the limits; kTimeLimit: none found in time).
FootstepPlan PlanFootsteps(const terrain_io::Terrain& terrain, const PlannerOptions& options);

}  // namespace footstep_planner

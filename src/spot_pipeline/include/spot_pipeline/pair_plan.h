#pragma once
/// @file
/// The footstep planner's front-foot stances as spot_kinematics' pair plan: the hand-over from
/// planning (footstep_planner) to the gait (spot_kinematics), which only spot_pipeline, the layer
/// that depends on both, may make.

#include <footstep_planner/planner.h>
#include <spot_kinematics/gait.h>
#include <terrain_io/terrain.h>

namespace spot_pipeline {

/// The planner's front-foot stances as spot_kinematics' pair plan (footholds at their stones'
/// heights, stone names, the moved side; status "optimal" for a certified plan, else
/// "feasible"). `terrain` is the one the plan was made on.
[[nodiscard]] spot_kinematics::PairPlan ToPairPlan(const footstep_planner::FootstepPlan& plan,
                                                   const terrain_io::Terrain& terrain);

}  // namespace spot_pipeline

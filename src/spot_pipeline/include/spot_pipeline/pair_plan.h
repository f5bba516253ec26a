#pragma once
/// @file
/// Header-only (it needs footstep_planner, which the spot_sim library does not link; include it
/// only from code that links footstep_planner, as the success benchmarks do): the planner's
/// front-foot stances as spot_kinematics' pair plan.

#include <Eigen/Core>
#include <footstep_planner/planner.h>
#include <spot_kinematics/gait.h>
#include <terrain_io/terrain.h>

namespace spot_sim {

/// The planner's front-foot stances as spot_kinematics' pair plan (footholds at their stones'
/// heights, stone names, the moved side). `terrain` is the one the plan was made on.
inline spot_kinematics::PairPlan ToPairPlan(const footstep_planner::FootstepPlan& p,
                                            const terrain_io::Terrain& terrain) {
  spot_kinematics::PairPlan plan;
  plan.status = p.status == gcs::SolveStatus::kOptimal ? "optimal" : "feasible";
  plan.cost = p.cost;
  for (const auto& s : p.steps) {
    spot_kinematics::PlanStep st;
    const auto& ls = terrain.stones[static_cast<std::size_t>(s.left_stone)];
    const auto& rs = terrain.stones[static_cast<std::size_t>(s.right_stone)];
    st.left = Eigen::Vector3d(s.left.x(), s.left.y(), ls.z());
    st.right = Eigen::Vector3d(s.right.x(), s.right.y(), rs.z());
    st.left_stone = ls.name();
    st.right_stone = rs.name();
    if (s.moved == footstep_planner::Moved::kLeft) st.moved = spot_kinematics::Side::kLeft;
    if (s.moved == footstep_planner::Moved::kRight) st.moved = spot_kinematics::Side::kRight;
    plan.steps.push_back(st);
  }
  return plan;
}

}  // namespace spot_sim

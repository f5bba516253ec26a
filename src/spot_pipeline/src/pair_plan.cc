#include "spot_pipeline/pair_plan.h"

#include <cstddef>

#include <Eigen/Core>

namespace spot_pipeline {

spot_kinematics::PairPlan ToPairPlan(const footstep_planner::FootstepPlan& p,
                                     const terrain_io::Terrain& terrain) {
  spot_kinematics::PairPlan plan;
  plan.status = p.status == gcs::SolveStatus::kOptimal ? "optimal" : "feasible";
  plan.cost = p.cost;
  for (const auto& s : p.steps) {
    spot_kinematics::PlanStep st;
    const auto& ls = terrain.stones.at(static_cast<std::size_t>(s.left_stone));
    const auto& rs = terrain.stones.at(static_cast<std::size_t>(s.right_stone));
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

}  // namespace spot_pipeline

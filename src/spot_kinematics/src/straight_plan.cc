#include "spot_kinematics/straight_plan.h"

namespace spot_kinematics {

PairPlan StraightPairPlan(int n_steps, double step, double half_width, double x0) {
  PairPlan plan;
  plan.status = "optimal";
  PlanStep s;
  s.left = Eigen::Vector3d(x0, half_width, 0.0);
  s.right = Eigen::Vector3d(x0, -half_width, 0.0);
  s.left_stone = s.right_stone = "ground";
  plan.steps.push_back(s);
  for (int i = 0; i < n_steps; ++i) {
    if (i % 2 == 0) {
      s.left.x() += step;
      s.moved = Side::kLeft;
    } else {
      s.right.x() += step;
      s.moved = Side::kRight;
    }
    plan.steps.push_back(s);
  }
  return plan;
}

}  // namespace spot_kinematics

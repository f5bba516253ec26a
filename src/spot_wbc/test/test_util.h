#pragma once
// Shared fixtures: the model and straight-walking gaits built with spot_kinematics' gait
// functions from hand-made footstep sequences on flat ground.
#include <string>
#include <vector>

#include "spot_kinematics/gait.h"
#include "spot_kinematics/model.h"
#include "spot_wbc/gait_input.h"

namespace spot_wbc::test {

inline const spot_kinematics::Model& SpotModel() {
  static const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
  return model;
}

/// Flat terrain (one big stone at height z) and a front-foot plan of `pairs` alternating
/// steps of length `step` along +x starting with the left foot.
inline spot_kinematics::GaitResult StraightGait(int pairs, double step, double z = 0.0) {
  spot_kinematics::Terrain terrain;
  spot_kinematics::Stone st;
  st.name = "ground";
  st.polygon = {{-2.0, -1.0}, {6.0, -1.0}, {6.0, 1.0}, {-2.0, 1.0}};
  st.z = z;
  terrain.stones.push_back(st);
  spot_kinematics::PairPlan plan;
  plan.status = "optimal";
  spot_kinematics::PlanStep s0;
  s0.left = {0.4, 0.15, z};
  s0.right = {0.4, -0.15, z};
  s0.left_stone = s0.right_stone = "ground";
  plan.steps.push_back(s0);
  for (int i = 0; i < 2 * pairs; ++i) {
    spot_kinematics::PlanStep s = plan.steps.back();
    if (i % 2 == 0) {
      s.left.x() += step;
      s.moved = spot_kinematics::Side::kLeft;
    } else {
      s.right.x() += step;
      s.moved = spot_kinematics::Side::kRight;
    }
    plan.steps.push_back(s);
  }
  return spot_kinematics::BuildGait(SpotModel(), plan, terrain);
}

inline std::vector<StepSpec> StraightSteps(int pairs, double step, double z = 0.0) {
  const auto gait = StraightGait(pairs, step, z);
  if (!gait.is_success()) throw std::runtime_error("test gait failed: " + gait.message);
  return StepsFromStances(gait.stances);
}

}  // namespace spot_wbc::test

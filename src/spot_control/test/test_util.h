#pragma once
// Helpers of the spot_control tests: the model and hand-made straight-walk gaits (spot_sim's
// tests have the same ones plus its terrains).
#include <vector>

#include <spot_kinematics/gait.h>
#include <spot_kinematics/straight_plan.h>
#include <spot_kinematics/model.h>

#include "spot_control/gait_trajectory.h"

namespace spot_control::test {

/// The workspace's Spot model (spot_kinematics' default URDF), loaded once.
inline const spot_kinematics::Model& model() {
  static const spot_kinematics::Model m = spot_kinematics::LoadDefaultModel();
  return m;
}

/// spot_kinematics terrain of one big flat stone for BuildGait.
inline spot_kinematics::Terrain FlatKinematicsTerrain(double x0 = -1.5, double x1 = 3.0) {
  spot_kinematics::Terrain t;
  spot_kinematics::Stone s;
  s.name = "ground";
  s.polygon = {{x0, -1.0}, {x1, -1.0}, {x1, 1.0}, {x0, 1.0}};
  t.stones.push_back(s);
  return t;
}

}  // namespace spot_control::test

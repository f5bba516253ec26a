#pragma once
// Shared helpers of the spot_sim tests: flat terrains and hand-made straight-walk gaits.
#include <vector>

#include <spot_kinematics/gait.h>
#include <spot_kinematics/straight_plan.h>
#include <spot_kinematics/model.h>
#include <terrain_io/stone.h>

#include <spot_control/gait_trajectory.h>

namespace spot_sim {
using spot_control::GaitTrajectoryOptions;
using spot_control::GaitTrajectoryStats;
using spot_control::TrajectoryFromGait;
}  // namespace spot_sim

namespace spot_sim::test {

/// The workspace's Spot model (spot_kinematics' default URDF), loaded once.
inline const spot_kinematics::Model& model() {
  static const spot_kinematics::Model m = spot_kinematics::LoadDefaultModel();
  return m;
}

/// One big square stone centred at (cx, 0), side `side`, at height z.
inline terrain_io::Stone square(const std::string& name, double x0, double x1, double y0,
                                double y1, double z = 0.0) {
  return terrain_io::Stone(name, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, z);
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

}  // namespace spot_sim::test

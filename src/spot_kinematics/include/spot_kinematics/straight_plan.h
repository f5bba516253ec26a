#pragma once
/// @file
/// A hand-made pair plan for tests and benchmarks that need one without a planner.

#include "spot_kinematics/gait.h"

namespace spot_kinematics {

/// A straight walk on flat ground ("ground" stones, z = 0): the front feet start at
/// (x0, +-half_width) and alternate steps of `step` along +x, left first, `n_steps` steps
/// (status "optimal", cost 0).
[[nodiscard]] PairPlan StraightPairPlan(int n_steps, double step, double half_width = 0.17,
                                        double x0 = 0.3);

}  // namespace spot_kinematics

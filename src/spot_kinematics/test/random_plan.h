#pragma once
/// Random front-foot pair plans that satisfy given footstep-planner limits (heading +x), used to
/// validate the planner limits under which the gait is guaranteed (gait_limits_test.cc).
#include <algorithm>
#include <cmath>
#include <random>

#include "spot_kinematics/gait.h"

namespace spot_kinematics::test {

/// The footstep_planner options that shape a plan (footstep_plan --step, --sprawl-x, --sprawl-y,
/// --lr-margin with --heading +x, --min-separation).
struct PlannerLimits {
  double step = 0.4;
  double sprawl_x = 0.5;
  double sprawl_y = 0.5;
  double lr_margin = 0.0;
  double min_separation = 0.0;
};

/// True if the pair stance (left, right) satisfies the limits (1e-12 slack).
inline bool StanceOk(const Eigen::Vector3d& l, const Eigen::Vector3d& r, const PlannerLimits& lim) {
  const Eigen::Vector2d d = (l - r).head<2>();
  return std::abs(d.x()) <= lim.sprawl_x + 1e-12 && std::abs(d.y()) <= lim.sprawl_y + 1e-12 &&
         d.y() >= lim.lr_margin - 1e-12 && d.norm() >= lim.min_separation - 1e-12;
}

/// Shortest step of a generated plan (m): with footstep_plan's default --max-visits 1 every step
/// lands on another stone, so it spans at least a gap between stones (terrain_gen grids: --gap,
/// the default terrain: 0.07 m and more).
inline constexpr double kMinStepLength = 0.06;

/// A plan of `steps` front steps on flat ground (z = 0) heading +x. Steps alternate sides with
/// probability 0.75 (else the same side steps again); each swing moves by (dx, dy) inside the
/// step box, biased to the box's corners as a steps-cost optimum is: dx = step with probability
/// 0.5, else uniform in [-backward_fraction step, step] (no backward step by default), dy at
/// +-step with probability 0.25, else uniform.
/// Every step is at least kMinStepLength long and every stance satisfies the limits (rejection
/// sampling; after 200 tries the other foot steps instead).
inline PairPlan RandomPlan(std::mt19937_64& rng, const PlannerLimits& lim, int steps,
                           double backward_fraction = 0.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PairPlan plan;
  plan.status = "feasible";
  PlanStep s;
  const double w_lo = std::max({lim.lr_margin, lim.min_separation, 0.0});
  for (int tries = 0; tries < 1000; ++tries) {
    const double w = w_lo + u(rng) * (lim.sprawl_y - w_lo);
    const double dx = (2.0 * u(rng) - 1.0) * std::min(0.1, lim.sprawl_x);
    s.left = Eigen::Vector3d(dx / 2, w / 2, 0.0);
    s.right = Eigen::Vector3d(-dx / 2, -w / 2, 0.0);
    if (StanceOk(s.left, s.right, lim)) break;
  }
  plan.steps.push_back(s);
  bool left = u(rng) < 0.5;
  for (int k = 0; k < steps; ++k) {
    if (k > 0 && u(rng) < 0.75) left = !left;
    bool stepped = false;
    for (int tries = 0; tries < 400 && !stepped; ++tries) {
      if (tries == 200) left = !left;  // this side is boxed in: step with the other foot
      const double dx = u(rng) < 0.5 ? lim.step
                                     : (backward_fraction > 0.0
                                            ? -backward_fraction + (1.0 + backward_fraction) * u(rng)
                                            : u(rng)) *
                                           lim.step;
      const double dy = u(rng) < 0.25 ? (u(rng) < 0.5 ? -lim.step : lim.step)
                                      : (2.0 * u(rng) - 1.0) * lim.step;
      if (std::hypot(dx, dy) < kMinStepLength) continue;
      PlanStep n = plan.steps.back();
      Eigen::Vector3d& f = left ? n.left : n.right;
      f += Eigen::Vector3d(dx, dy, 0.0);
      if (!StanceOk(n.left, n.right, lim)) continue;
      n.moved = left ? Side::kLeft : Side::kRight;
      plan.steps.push_back(n);
      stepped = true;
    }
  }
  return plan;
}

}  // namespace spot_kinematics::test

// The dense reference (DenseReference) against the laws it must satisfy, on a solved gait:
// Newton's law for the whole-body CoM, Euler's law for the centroidal angular momentum, and
// feet on their footholds standing still, every 1 ms sample, all computed with
// spot_kinematics' own functions from the dense (base, joints) alone.
//
// Forces: the knot forces, linear in time between the knots of the step containing t (what
// spot_pipeline feeds forward); a force acts at its foot's foothold.
// Derivatives: central differences over the 1 ms samples. The CoM is matched to 1e-10 m, so
// the second difference has round-off ~4e-10 / 1e-6 = 4e-4 m/s^2 (0.02 N on 50 kg); the
// truncation error of the cubic is zero. Bounds (issue 12): the largest Newton residual
// |m a - sum f - m g| and the largest Euler residual |dH/dt - sum (c - r) x f| / l, l = 1 m
// (torque expressed as the force at 1 m that makes it), <= 5 % of m g.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "spot_kinematics/kinematics.h"
#include "spot_wbc/trajectory.h"
#include "test_util.h"

namespace spot_wbc {
namespace {

Eigen::Isometry3d PoseOf(const DenseSample& d) {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = d.position;
  b.linear() = d.orientation.normalized().toRotationMatrix();
  return b;
}

struct Residuals {
  double newton = 0.0;  ///< N
  double euler = 0.0;   ///< N m
  double foot_position = 0.0;  ///< m, feet on their footholds
  double foot_speed = 0.0;     ///< m/s, feet on their footholds
};

/// Residuals of a dense trajectory of `plan` (samples at `rate`).
Residuals measure(const spot_kinematics::Model& model, const GaitPlanResult& plan,
                  const std::vector<DenseSample>& dense, double rate) {
  spot_kinematics::Data data(model);
  const double m = model.total_mass;
  const std::size_t n = dense.size();
  std::vector<Eigen::Vector3d> com(n), H(n);
  std::vector<std::array<Eigen::Vector3d, 4>> feet(n);
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Isometry3d base = PoseOf(dense[j]);
    com[j] = spot_kinematics::CenterOfMass(model, data, base, dense[j].joints);
    feet[j] = data.foot_position;
    H[j] = spot_kinematics::ComputeCentroidalMomentum(model, data, dense[j].v).tail<3>();
  }
  Residuals r;
  const double dt = 1.0 / rate;
  for (std::size_t j = 1; j + 1 < n; ++j) {
    const double t = dense[j].t;
    // The step containing t and its knot interval.
    std::size_t k = 0;
    while (k + 1 < plan.steps.size() && plan.step_start[k + 1] <= t + 1e-12) ++k;
    const auto& knots = plan.steps[k].solution.knots;
    const double local = t - plan.step_start[k];
    std::size_t i = 0;
    while (i + 2 < knots.size() && knots[i + 1].t <= local) ++i;
    const double a = std::clamp((local - knots[i].t) / (knots[i + 1].t - knots[i].t), 0.0, 1.0);
    Eigen::Vector3d fsum = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    const int sw = spot_kinematics::LegIndex(plan.specs[k].swing);
    for (std::size_t l = 0; l < 4; ++l) {
      const Eigen::Vector3d f = (1 - a) * knots[i].force[l] + a * knots[i + 1].force[l];
      const bool landed = static_cast<int>(l) == sw && i + 1 > knots.size() / 2;
      const Eigen::Vector3d c = (landed ? plan.specs[k].end.feet : plan.specs[k].start.feet)[l];
      fsum += f;
      moment += (c - com[j]).cross(f);
      // A foot on its foothold over the whole interval: at the foothold, not moving.
      if (knots[i].contact[l] && knots[i + 1].contact[l]) {
        const Eigen::Vector3d target = c + Eigen::Vector3d(0, 0, model.foot_radius);
        r.foot_position = std::max(r.foot_position, (feet[j][l] - target).norm());
        // Speed where both neighbours lie in the same interval.
        const double t0 = plan.step_start[k] + knots[i].t, t1 = plan.step_start[k] + knots[i + 1].t;
        if (dense[j - 1].t >= t0 - 1e-12 && dense[j + 1].t <= t1 + 1e-12) {
          r.foot_speed = std::max(r.foot_speed, (feet[j + 1][l] - feet[j - 1][l]).norm() / (2 * dt));
        }
      } else if (!knots[i].loaded[l] && !knots[i + 1].loaded[l]) {
        EXPECT_EQ(f.norm(), 0.0) << "a foot off its foothold carries force at t = " << t;
      }
    }
    const Eigen::Vector3d acc = (com[j + 1] - 2 * com[j] + com[j - 1]) / (dt * dt);
    const Eigen::Vector3d Hd = (H[j + 1] - H[j - 1]) / (2 * dt);
    r.newton = std::max(r.newton, (m * acc - fsum - m * Eigen::Vector3d(0, 0, -kGravity)).norm());
    r.euler = std::max(r.euler, (Hd - moment).norm());
  }
  return r;
}

TEST(DenseReference, SatisfiesNewtonEulerAndHoldsStanceFeet) {
  const auto& model = test::SpotModel();
  const auto steps = test::StraightSteps(1, 0.2);
  const WbcOptions o;
  const GaitPlanResult plan = PlanGaitTrajectory(model, steps, o);
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    ASSERT_TRUE(plan.steps[k].is_success()) << "step " << k << ": " << plan.steps[k].message();
  }
  const double rate = 1000.0;
  const auto dense = DenseReference(model, plan, rate);
  ASSERT_EQ(dense.size(), static_cast<std::size_t>(std::floor(plan.duration() * rate + 1e-9)) + 1);
  const double mg = model.total_mass * kGravity;
  const Residuals r = measure(model, plan, dense, rate);
  RecordProperty("newton_residual_N", std::to_string(r.newton));
  RecordProperty("euler_residual_Nm", std::to_string(r.euler));
  std::printf("dense reference: Newton %.2f N, Euler %.2f N m, feet %.2e m, %.2e m/s (m g = %.0f N)\n",
              r.newton, r.euler, r.foot_position, r.foot_speed, mg);
  EXPECT_LE(r.newton, 0.05 * mg);
  EXPECT_LE(r.euler, 0.05 * mg * 1.0);
  EXPECT_LT(r.foot_position, 1e-6);   // IK to 1e-9; the footholds are exact targets
  EXPECT_LT(r.foot_speed, 1e-3);
  // It passes through the solution's knots (the NLP's tolerances).
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const auto& kn = plan.steps[k].solution.knots[4];
    const double tk = plan.step_start[k] + kn.t;
    const auto j = static_cast<std::size_t>(std::lround(tk * rate));
    // The nearest sample is within 0.5 ms of the knot: positions within 0.5 ms x speed.
    EXPECT_LT((dense[j].com - kn.com).norm(), 5e-4) << "step " << k;
  }
  // The knot interpolation alone (the former reference) breaks Newton's law on the same plan:
  // the comparison shows what the check detects.
  const Residuals old = measure(model, plan, ResampleTrajectory(plan, rate), rate);
  std::printf("knot interpolation: Newton %.2f N, Euler %.2f N m, feet %.2e m, %.2e m/s\n", old.newton,
              old.euler, old.foot_position, old.foot_speed);
  EXPECT_GT(old.newton, r.newton);
}

TEST(DenseReference, RejectsBadInput) {
  const auto& model = test::SpotModel();
  GaitPlanResult empty;
  EXPECT_THROW((void)DenseReference(model, empty, 1000.0), std::invalid_argument);
  GaitPlanResult one;
  one.steps.resize(1);
  one.step_start = {0.0};
  EXPECT_THROW((void)DenseReference(model, one, 1000.0), std::invalid_argument);  // no specs
  EXPECT_THROW((void)DenseReference(model, one, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace spot_wbc

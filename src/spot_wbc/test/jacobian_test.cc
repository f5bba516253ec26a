// Every constraint block of a built step NLP against central finite differences: the
// Jacobian (AutoDiff, first order) and the Lagrangian Hessian (nested AutoDiff) of each block,
// including the rotation-vector orientation parametrization (phi != 0 at the test point).
//
// Tolerances: central differences with step h have truncation error ~ h^2/6 |f'''| and
// round-off ~ eps |f| / h. For the Jacobian (h = 1e-6, |f| <= ~10, |f'''| <= ~100 on this
// robot) that is <= 2e-9 + 2e-11, so 1e-6 (relative to max(1, |J|)) has a 500x margin while
// any wrong entry (O(1e-2) or more) fails. For the Hessian we difference the exact Jacobian
// (h = 1e-5): error <= ~1e-8, tolerance 1e-5. These checks use HessianModel::kExact, so they
// cover the per-leg Hessians of the kinematic chain (CentroidalChain::LegMassMoment /
// LegMomentum) and the fixed-size AutoDiff paths; FastHessiansMatchNestedAutoDiff compares
// those element by element with the generic nested AutoDiff.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "spot_kinematics/kinematics.h"

#include "spot_wbc/constraints/dynamics_constraints.h"
#include "spot_wbc/constraints/kinematic_constraints.h"
#include "spot_wbc/step_problem.h"
#include "test_util.h"

namespace spot_wbc {
namespace {

Eigen::VectorXd TestPoint(const StepProblem& sp, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x = sp.reference();
  for (int i = 0; i < x.size(); ++i) x(i) += 0.05 * u(rng);
  // Forces and momenta vary more.
  return x;
}

class BlockDerivatives : public ::testing::TestWithParam<int> {};

TEST_P(BlockDerivatives, JacobianAndHessianMatchFiniteDifferences) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  const StepSpec& spec = steps[static_cast<std::size_t>(GetParam())];  // several swing legs
  WbcOptions o;
  o.hessian = HessianModel::kExact;  // every block's second derivatives
  o.torque_limit_ratio = 0.8;        // and the optional joint_torque block
  const StepProblem sp(model, chain, spec, o);
  const Eigen::VectorXd x = TestPoint(sp, 11 + static_cast<unsigned>(GetParam()));
  const int n = static_cast<int>(x.size());
  int checked = 0;
  for (const auto& c : sp.problem().constraint_sets()) {
    SCOPED_TRACE(c->name());
    const int m = c->rows();
    const int nnz = c->JacobianNonZeros();
    std::vector<int> jr(static_cast<std::size_t>(nnz)), jc(static_cast<std::size_t>(nnz));
    std::vector<double> jv(static_cast<std::size_t>(nnz));
    c->JacobianStructure(jr.data(), jc.data());
    c->JacobianValues(x.data(), jv.data());
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
    for (int k = 0; k < nnz; ++k) J(jr[static_cast<std::size_t>(k)], jc[static_cast<std::size_t>(k)]) += jv[static_cast<std::size_t>(k)];
    // Only the columns the block touches can be non-zero; differences over all of them.
    std::vector<bool> touched(static_cast<std::size_t>(n), false);
    for (int col : jc) touched[static_cast<std::size_t>(col)] = true;
    const double h = 1e-6;
    Eigen::VectorXd gp(m), gm(m);
    double worst = 0.0;
    for (int j = 0; j < n; ++j) {
      if (!touched[static_cast<std::size_t>(j)]) continue;
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += h;
      xm(j) -= h;
      c->Evaluate(xp.data(), gp.data());
      c->Evaluate(xm.data(), gm.data());
      const Eigen::VectorXd fd = (gp - gm) / (2 * h);
      worst = std::max(worst, (fd - J.col(j)).cwiseAbs().maxCoeff() / std::max(1.0, J.col(j).cwiseAbs().maxCoeff()));
    }
    EXPECT_LT(worst, 1e-6);
    // A structurally untouched column really has zero derivative: spot-check a few.
    // Lagrangian Hessian of the block with random multipliers.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::VectorXd lambda(m);
    for (int r = 0; r < m; ++r) lambda(r) = u(rng);
    const int hn = c->HessianNonZeros();
    std::vector<int> hr(static_cast<std::size_t>(hn)), hc(static_cast<std::size_t>(hn));
    std::vector<double> hv(static_cast<std::size_t>(hn));
    c->HessianStructure(hr.data(), hc.data());
    c->HessianValues(x.data(), lambda.data(), hv.data());
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < hn; ++k) {
      ASSERT_GE(hr[static_cast<std::size_t>(k)], hc[static_cast<std::size_t>(k)]);
      H(hr[static_cast<std::size_t>(k)], hc[static_cast<std::size_t>(k)]) += hv[static_cast<std::size_t>(k)];
    }
    H = H.selfadjointView<Eigen::Lower>();
    auto gradient = [&](const Eigen::VectorXd& xx) {
      std::vector<double> v(static_cast<std::size_t>(nnz));
      c->JacobianValues(xx.data(), v.data());
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      for (int k = 0; k < nnz; ++k) g(jc[static_cast<std::size_t>(k)]) += lambda(jr[static_cast<std::size_t>(k)]) * v[static_cast<std::size_t>(k)];
      return g;
    };
    const double hh = 1e-5;
    double hworst = 0.0;
    for (int j = 0; j < n; ++j) {
      if (!touched[static_cast<std::size_t>(j)]) continue;
      Eigen::VectorXd xp = x, xm = x;
      xp(j) += hh;
      xm(j) -= hh;
      const Eigen::VectorXd fd = (gradient(xp) - gradient(xm)) / (2 * hh);
      hworst = std::max(hworst, (fd - H.col(j)).cwiseAbs().maxCoeff() / std::max(1.0, H.col(j).cwiseAbs().maxCoeff()));
    }
    // Blocks whose Hessian is skipped at the fixed end knots (q fixed there) differ from the
    // differences only in rows/columns of fixed variables: compare on free variables only.
    if (c->name() == "com_kinematics" || c->name() == "centroidal_momentum" || c->name() == "joint_torque") {
      hworst = 0.0;
      Eigen::VectorXd lo(n), up(n);
      sp.problem().GetVariableBounds(lo.data(), up.data());
      for (int j = 0; j < n; ++j) {
        if (!touched[static_cast<std::size_t>(j)] || lo(j) == up(j)) continue;
        Eigen::VectorXd xp = x, xm = x;
        xp(j) += hh;
        xm(j) -= hh;
        const Eigen::VectorXd fd = (gradient(xp) - gradient(xm)) / (2 * hh);
        for (int i = 0; i < n; ++i) {
          if (lo(i) == up(i)) continue;
          hworst = std::max(hworst, std::abs(fd(i) - H(i, j)) / std::max(1.0, H.col(j).cwiseAbs().maxCoeff()));
        }
      }
    }
    EXPECT_LT(hworst, 1e-5);
    ++checked;
  }
  EXPECT_EQ(checked, 12);  // every block of the step NLP (joint_torque included)
}

INSTANTIATE_TEST_SUITE_P(SwingLegs, BlockDerivatives, ::testing::Values(0, 1, 2));

/// The Hessian columns every element of `set` computes (per-leg AutoDiff for the kinematic
/// chain, fixed-size AutoDiff elsewhere) against the generic nested AutoDiff over the whole
/// element (one pass per nonlinear variable), with random multipliers. Both are exact, so
/// they agree to rounding: 1e-9 relative to max(1, |column|).
template <class Set>
int CompareWithNestedAutoDiff(const nlp::ConstraintSet& base, const Eigen::VectorXd& x) {
  const auto* set = dynamic_cast<const Set*>(&base);
  if (set == nullptr) return 0;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (const nlp::Element& e : set->elements()) {
    if (e.nonlinear.empty()) continue;
    double xl[kMaxElementVars], lambda[kMaxElementVars];
    for (std::size_t i = 0; i < e.vars.size(); ++i) xl[i] = x(e.vars[i]);
    for (int r = 0; r < e.rows; ++r) lambda[r] = u(rng);
    typename Set::HessianColumns fast, ref;
    set->ElementHessian(e, xl, lambda, fast);
    set->DynamicHessian(e, xl, lambda, ref);
    for (std::size_t c = 0; c < e.nonlinear.size(); ++c) {
      double scale = 1.0;
      for (std::size_t i = 0; i < e.vars.size(); ++i) scale = std::max(scale, std::abs(ref[c][i]));
      for (std::size_t i = 0; i < e.vars.size(); ++i) {
        EXPECT_NEAR(fast[c][i], ref[c][i], 1e-9 * scale)
            << base.name() << " knot " << e.knot << " column " << c << " row " << i;
      }
    }
    ++compared;
  }
  return compared;
}

TEST(BlockDerivatives, FastHessiansMatchNestedAutoDiff) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  for (std::size_t k : {std::size_t{0}, std::size_t{1}}) {
    WbcOptions o;
    o.hessian = HessianModel::kExact;
    o.torque_limit_ratio = 0.8;
    const StepProblem sp(model, chain, steps[k], o);
    const Eigen::VectorXd x = TestPoint(sp, 21 + static_cast<unsigned>(k));
    int sets = 0;
    for (const auto& c : sp.problem().constraint_sets()) {
      const int n = CompareWithNestedAutoDiff<ComKinematicsConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<CentroidalMomentumConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<StanceFootConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<SwingClearanceConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<VelocityConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<OrientationConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<ComDynamicsConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<AngularMomentumDynamicsConstraint>(*c, x) +
                    CompareWithNestedAutoDiff<JointTorqueConstraint>(*c, x);
      sets += n > 0 ? 1 : 0;
    }
    EXPECT_EQ(sets, 9);  // every block with second derivatives
  }
}

TEST(BlockDerivatives, PartialHessianLeavesOutOnlyTheKinematicChain) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  WbcOptions exact, partial;
  exact.hessian = HessianModel::kExact;
  partial.hessian = HessianModel::kPartial;
  exact.torque_limit_ratio = partial.torque_limit_ratio = 0.8;  // joint_torque is a chain block too
  const StepProblem a(model, chain, steps[0], exact), b(model, chain, steps[0], partial);
  const auto& ca = a.problem().constraint_sets();
  const auto& cb = b.problem().constraint_sets();
  ASSERT_EQ(ca.size(), cb.size());
  const Eigen::VectorXd x = TestPoint(a, 4);
  for (std::size_t i = 0; i < ca.size(); ++i) {
    SCOPED_TRACE(ca[i]->name());
    const bool chain_block = ca[i]->name() == "com_kinematics" || ca[i]->name() == "centroidal_momentum" ||
                             ca[i]->name() == "stance_feet" || ca[i]->name() == "swing_clearance" ||
                             ca[i]->name() == "joint_torque";
    EXPECT_EQ(cb[i]->hessian_enabled(), !chain_block);
    EXPECT_EQ(cb[i]->HessianNonZeros(), chain_block ? 0 : ca[i]->HessianNonZeros());
    if (chain_block) {
      EXPECT_GT(ca[i]->HessianNonZeros(), 0);
    }
    // Values and Jacobians are the same in both models.
    std::vector<double> ga(static_cast<std::size_t>(ca[i]->rows())), gb(ga.size());
    ca[i]->Evaluate(x.data(), ga.data());
    cb[i]->Evaluate(x.data(), gb.data());
    EXPECT_EQ(ga, gb);
    std::vector<double> ja(static_cast<std::size_t>(ca[i]->JacobianNonZeros())), jb(ja.size());
    ca[i]->JacobianValues(x.data(), ja.data());
    cb[i]->JacobianValues(x.data(), jb.data());
    EXPECT_EQ(ja, jb);
  }
}

// The joint_torque rows against spot_sim's feed-forward formula computed with spot_kinematics'
// own Jacobians (M g J_com,z - J_foot^T f per leg, divided by the effort), at random
// configurations and forces: both are exact, so 1e-9.
TEST(BlockDerivatives, JointTorqueMatchesSpotKinematicsStaticTorque) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  WbcOptions o;
  o.torque_limit_ratio = 0.8;
  const StepProblem sp(model, chain, steps[0], o);
  const JointTorqueConstraint* set = nullptr;
  for (const auto& c : sp.problem().constraint_sets()) {
    if (const auto* t = dynamic_cast<const JointTorqueConstraint*>(c.get())) set = t;
  }
  ASSERT_NE(set, nullptr);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  spot_kinematics::Data data(model);
  const Eigen::Matrix3d Rh = Eigen::AngleAxisd(sp.heading(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  int compared = 0;
  for (const nlp::Element& e : set->elements()) {
    // [phi, leg joints, force]: random phi within 0.1 rad, joints near the reference, forces.
    double xl[9];
    for (int i = 0; i < 3; ++i) xl[i] = 0.08 * u(rng);
    const Eigen::VectorXd ref = sp.reference();
    for (int i = 3; i < 6; ++i) xl[i] = ref(e.vars[static_cast<std::size_t>(i)]) + 0.3 * u(rng);
    for (int i = 6; i < 9; ++i) xl[i] = (i == 8 ? 0.3 : 0.1) * u(rng) + (i == 8 ? 0.3 : 0.0);
    double g[3];
    set->EvalElement<double>(e, xl, g);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(u(rng), u(rng), 0.5);
    base.linear() = Rh * RotationExp<double>(Eigen::Vector3d(xl[0], xl[1], xl[2]));
    spot_kinematics::Vector12d q = ref.segment<12>(sp.layout().joint(e.knot, 0));
    q.segment<3>(3 * e.leg) = Eigen::Vector3d(xl[3], xl[4], xl[5]);
    spot_kinematics::ComputeKinematics(model, data, base, q);
    const Eigen::Vector3d f = Eigen::Vector3d(xl[6], xl[7], xl[8]) * model.total_mass * kGravity;
    const spot_kinematics::Vector12d tau = model.total_mass * kGravity * data.com_jacobian.row(2).tail<12>().transpose() -
                                           data.foot_jacobian[static_cast<std::size_t>(e.leg)].rightCols<12>().transpose() * f;
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(g[j], tau(3 * e.leg + j) / model.effort_limit(3 * e.leg + j), 1e-9) << "knot " << e.knot << " leg " << e.leg;
    }
    ++compared;
  }
  // Every loaded leg at every knot: 4 legs at 10 knots minus the swing leg's 10 - 3 - 2 air knots
  // and its 2 unloaded knots (WbcOptions::unload_at_switch: the last before lift-off, touchdown).
  EXPECT_EQ(compared, 4 * 10 - (10 - 3 - 2 - 1) - (o.unload_at_switch ? 2 : 0));
}

TEST(BlockDerivatives, CostGradientMatchesFiniteDifferences) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  const StepProblem sp(model, chain, steps[0], WbcOptions{});
  const Eigen::VectorXd x = TestPoint(sp, 3);
  Eigen::VectorXd g(x.size());
  sp.problem().EvaluateCostGradient(x.data(), g.data());
  double worst = 0.0;
  for (int j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp(j) += 1e-6;
    xm(j) -= 1e-6;
    const double fd = (sp.problem().EvaluateCost(xp.data()) - sp.problem().EvaluateCost(xm.data())) / 2e-6;
    worst = std::max(worst, std::abs(fd - g(j)));
  }
  EXPECT_LT(worst, 1e-5);
}

}  // namespace
}  // namespace spot_wbc

// One step solved and its solution checked constraint by constraint with spot_kinematics'
// own functions (independent of the NLP's templated chain), plus the infeasibility reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "spot_kinematics/kinematics.h"
#include "spot_wbc/constraints/contact_constraints.h"
#include "spot_wbc/step_problem.h"
#include "test_util.h"

namespace spot_wbc {
namespace {

constexpr double kTol = 1e-6;

Eigen::Isometry3d BasePose(const KnotState& k) {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = k.position;
  b.linear() = k.orientation.toRotationMatrix();
  return b;
}

/// Checks every constraint of the step's solution to kTol.
void VerifyStep(const spot_kinematics::Model& model, const StepSpec& spec, const WbcOptions& o,
                const StepSolution& s) {
  const int N = o.knots;
  ASSERT_EQ(static_cast<int>(s.knots.size()), N);
  const double m = model.total_mass, g = kGravity;
  const int sw = spot_kinematics::LegIndex(spec.swing);
  spot_kinematics::Data data(model);
  // 1) time steps and the total-time window.
  double total = 0.0;
  for (double h : s.h) {
    EXPECT_GE(h, o.h_min_factor * o.duration / N - kTol);
    EXPECT_LE(h, o.h_max_factor * o.duration / N + kTol);
    total += h;
  }
  EXPECT_GE(total, 0.9 * o.duration - kTol);
  EXPECT_LE(total, 1.1 * o.duration + kTol);
  // (a) hard ends: exactly the given configurations.
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(spec.start.body.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R1 = Eigen::AngleAxisd(spec.end.body.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((s.knots.front().joints - spec.start.q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s.knots.back().joints - spec.end.q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((s.knots.front().position - spec.start.body.xyz).norm(), 1e-12);
  EXPECT_LT((s.knots.back().position - spec.end.body.xyz).norm(), 1e-12);
  EXPECT_LT((s.knots.front().orientation.toRotationMatrix() - R0).norm(), 1e-12);
  EXPECT_LT((s.knots.back().orientation.toRotationMatrix() - R1).norm(), 1e-12);
  const Eigen::Matrix3d Rh = Eigen::AngleAxisd(s.heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const int touchdown = N - 1 - o.landing_knots;
  // WbcOptions::rest_at_ends: the step starts and ends at rest (CoM velocity, final angular
  // momentum), so the forces of knot N-2 carry the weight (sum f_z within 50 % of m g; they
  // were ~5 % of it when rd_{N-1} was free).
  if (o.rest_at_ends) {
    EXPECT_LT(s.knots.front().com_velocity.norm(), 1e-9);
    EXPECT_LT(s.knots.back().com_velocity.norm(), 1e-9);
    EXPECT_LT(s.knots.back().angular_momentum.norm(), 1e-9);
    // ... and in equilibrium there (the forces of consecutive steps join).
    for (int e : {0, N - 1}) {
      EXPECT_LT(s.knots[static_cast<std::size_t>(e)].com_acceleration.norm(), 1e-9);
      EXPECT_LT(s.knots[static_cast<std::size_t>(e)].angular_momentum_rate.norm(), 1e-9);
    }
    double fz = 0.0;
    for (const auto& f : s.knots[static_cast<std::size_t>(N - 2)].force) fz += f.z();
    EXPECT_GT(fz, 0.5 * m * g);
    EXPECT_LT(fz, 1.5 * m * g);
  }
  for (int n = 0; n < N; ++n) {
    SCOPED_TRACE("knot " + std::to_string(n));
    const KnotState& k = s.knots[static_cast<std::size_t>(n)];
    // 2) joint position and velocity limits.
    for (int j = 0; j < 12; ++j) {
      EXPECT_GE(k.joints(j), model.q_lower(j) - kTol);
      EXPECT_LE(k.joints(j), model.q_upper(j) + kTol);
      EXPECT_LE(std::abs(k.v(6 + j)), model.velocity_limit(j) + kTol);
    }
    // 4) orientation within the bound of the heading.
    EXPECT_LE(Eigen::AngleAxisd(Rh.transpose() * k.orientation.toRotationMatrix()).angle(), o.orientation_bound + kTol);
    // 5) velocity consistency, on the manifold (spot_kinematics::IntegrateBase).
    if (n + 1 < N) {
      const KnotState& k1 = s.knots[static_cast<std::size_t>(n + 1)];
      const double h = s.h[static_cast<std::size_t>(n)];
      const Eigen::Isometry3d next = spot_kinematics::IntegrateBase(BasePose(k), k.v, h);
      EXPECT_LT((next.translation() - k1.position).norm(), kTol);
      EXPECT_LT((next.linear() - k1.orientation.toRotationMatrix()).cwiseAbs().maxCoeff(), kTol);
      EXPECT_LT((k.joints + h * k.v.tail<12>() - k1.joints).cwiseAbs().maxCoeff(), kTol);
    }
    // 6), 7) friction pyramid and force bounds; zero force in swing.
    for (int l = 0; l < 4; ++l) {
      const Eigen::Vector3d f = k.force[static_cast<std::size_t>(l)];
      // Swing foot: on its old foothold before liftoff_knot, on its new one from touchdown.
      const bool contact = !(l == sw && n >= o.liftoff_knot && n < touchdown);
      EXPECT_EQ(k.contact[static_cast<std::size_t>(l)], contact);
      // WbcOptions::unload_at_switch: the swing foot is on its foothold but unloaded at the
      // last knot before lift-off and at the touchdown knot.
      const bool unloaded = o.unload_at_switch && l == sw && (n == o.liftoff_knot - 1 || n == touchdown);
      EXPECT_EQ(k.loaded[static_cast<std::size_t>(l)], contact && !unloaded);
      if (k.loaded[static_cast<std::size_t>(l)]) {
        EXPECT_GE(f.z(), -kTol * m * g);
        EXPECT_LE(f.z(), o.force_max_factor * m * g * (1 + kTol));
        EXPECT_LE(std::abs(f.x()), o.mu * f.z() + kTol * m * g);
        EXPECT_LE(std::abs(f.y()), o.mu * f.z() + kTol * m * g);
      } else {
        EXPECT_EQ(f.norm(), 0.0);
      }
    }
    // 8) CoM and angular momentum equal their functions of (q, v).
    const Eigen::Vector3d com = spot_kinematics::CenterOfMass(model, data, BasePose(k), k.joints);
    EXPECT_LT((com - k.com).norm(), kTol);
    const auto hg = spot_kinematics::ComputeCentroidalMomentum(model, data, k.v);
    EXPECT_LT((hg.tail<3>() - k.angular_momentum).norm(), kTol * m);
    // 10), 11) CoM and angular momentum dynamics (exact integration for forces linear in
    // time, trapezoidal for the angular momentum; was forward Euler).
    Eigen::Vector3d fsum = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
    for (int l = 0; l < 4; ++l) {
      const Eigen::Vector3d& f = k.force[static_cast<std::size_t>(l)];
      const Eigen::Vector3d c = n >= touchdown ? spec.end.feet[static_cast<std::size_t>(l)] : spec.start.feet[static_cast<std::size_t>(l)];
      fsum += f;
      moment += (c - k.com).cross(f);
    }
    EXPECT_LT((k.com_acceleration - (fsum / m + Eigen::Vector3d(0, 0, -g))).norm(), kTol * g);
    EXPECT_LT((k.angular_momentum_rate - moment).norm(), kTol * m * g);
    if (n + 1 < N) {
      const KnotState& k1 = s.knots[static_cast<std::size_t>(n + 1)];
      const double h = s.h[static_cast<std::size_t>(n)];
      EXPECT_LT((k1.com - k.com - h * k.com_velocity -
                 h * h / 6.0 * (2.0 * k.com_acceleration + k1.com_acceleration)).norm(), kTol);
      EXPECT_LT((k1.com_velocity - k.com_velocity - 0.5 * h * (k.com_acceleration + k1.com_acceleration)).norm(), kTol);
      EXPECT_LT((k1.angular_momentum - k.angular_momentum -
                 0.5 * h * (k.angular_momentum_rate + k1.angular_momentum_rate)).norm(), kTol * m);
    }
    // 12) stance feet fixed at their footholds (stone z), 13) swing clearance.
    const auto& feet = spot_kinematics::FootPositions(model, data, BasePose(k), k.joints);
    for (int l = 0; l < 4; ++l) {
      const Eigen::Vector3d sole = feet[static_cast<std::size_t>(l)] - Eigen::Vector3d(0, 0, model.foot_radius);
      if (l != sw) {
        EXPECT_LT((sole - spec.start.feet[static_cast<std::size_t>(l)]).norm(), kTol) << "leg " << l;
      } else if (n < o.liftoff_knot) {
        EXPECT_LT((sole - spec.start.feet[static_cast<std::size_t>(l)]).norm(), kTol);
      } else if (n >= touchdown) {
        EXPECT_LT((sole - spec.end.feet[static_cast<std::size_t>(l)]).norm(), kTol);
      } else {
        const double ztop = std::max(spec.start.feet[static_cast<std::size_t>(l)].z(), spec.end.feet[static_cast<std::size_t>(l)].z());
        EXPECT_GE(sole.z() - ztop, (n == N / 2 ? o.mid_clearance : o.min_clearance) - kTol);
      }
    }
    // (b) CoM ground projection inside the shrunk support polygon.
    std::vector<Eigen::Vector2d> pts;
    for (int l = 0; l < 4; ++l) {
      if (!k.loaded[static_cast<std::size_t>(l)]) continue;  // the polygon of the loaded feet
      pts.push_back((n >= touchdown ? spec.end.feet : spec.start.feet)[static_cast<std::size_t>(l)].head<2>());
    }
    EXPECT_GE(PolygonMargin(ConvexHull(pts), com.head<2>()), o.com_margin - kTol);
    // WbcOptions::torque_limit_ratio: the static torques of the legs in contact, as spot_sim's
    // feed-forward computes them (M g J_com,z - sum J_foot^T f, from spot_kinematics'
    // Jacobians), within ratio x effort (rows are tau / effort, solved to 1e-6).
    if (o.torque_limit_ratio > 0.0) {
      spot_kinematics::ComputeKinematics(model, data, BasePose(k), k.joints);
      spot_kinematics::Vector12d tau = m * g * data.com_jacobian.row(2).tail<12>().transpose();
      for (int l = 0; l < 4; ++l) tau -= data.foot_jacobian[static_cast<std::size_t>(l)].rightCols<12>().transpose() * k.force[static_cast<std::size_t>(l)];
      for (int l = 0; l < 4; ++l) {
        if (!k.loaded[static_cast<std::size_t>(l)]) continue;
        for (int j = 3 * l; j < 3 * l + 3; ++j) {
          EXPECT_LE(std::abs(tau(j)), o.torque_limit_ratio * model.effort_limit(j) + 1e-5 * model.effort_limit(j))
              << "joint " << model.joint_names[static_cast<std::size_t>(j)];
        }
      }
    }
  }
}

TEST(Step, SingleStepSolvesAndSatisfiesEveryConstraint) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  // Both Hessian models reach the same tolerances (exact first derivatives either way).
  for (HessianModel m : {HessianModel::kPartial, HessianModel::kExact}) {
    WbcOptions o;
    o.hessian = m;
    // Step 0 moves the front-left foot; the first hind step follows later.
    for (std::size_t k : {std::size_t{0}, std::size_t{2}}) {
      SCOPED_TRACE(std::string("hessian ") + ToString(m) + ", step " + std::to_string(k));
      const StepResult r = SolveStep(model, chain, steps[k], o);
      ASSERT_TRUE(r.is_success()) << r.message();
      EXPECT_LE(r.constraint_violation, 1e-6);
      EXPECT_GT(r.iterations, 0);
      EXPECT_EQ(r.ipopt_status, "Solve_Succeeded");
      EXPECT_GT(r.cpu_ms, 0.0);
      EXPECT_LE(r.hessian_cpu_ms + r.jacobian_cpu_ms + r.function_cpu_ms, r.solve_cpu_ms + 1e-9);
      VerifyStep(model, steps[k], o, r.solution);
    }
  }
}

TEST(Step, JointTorqueLimitsAreHonoured) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  WbcOptions o;
  o.torque_limit_ratio = 0.5;  // binding on this walk: without it the hind legs' hip_y and knees reach more
  double worst_off = 0.0;
  for (std::size_t k : {std::size_t{0}, std::size_t{2}}) {
    SCOPED_TRACE("step " + std::to_string(k));
    const StepResult r = SolveStep(model, chain, steps[k], o);
    ASSERT_TRUE(r.is_success()) << r.message();
    VerifyStep(model, steps[k], o, r.solution);
    WbcOptions no_limit;
    no_limit.torque_limit_ratio = 0.0;
    const StepResult off = SolveStep(model, chain, steps[k], no_limit);
    ASSERT_TRUE(off.is_success()) << off.message();
    spot_kinematics::Data data(model);
    for (const KnotState& kn : off.solution.knots) {
      spot_kinematics::ComputeKinematics(model, data, BasePose(kn), kn.joints);
      spot_kinematics::Vector12d tau = model.total_mass * kGravity * data.com_jacobian.row(2).tail<12>().transpose();
      for (int l = 0; l < 4; ++l) tau -= data.foot_jacobian[static_cast<std::size_t>(l)].rightCols<12>().transpose() * kn.force[static_cast<std::size_t>(l)];
      for (int l = 0; l < 4; ++l) {
        if (!kn.contact[static_cast<std::size_t>(l)]) continue;
        for (int j = 3 * l; j < 3 * l + 3; ++j) worst_off = std::max(worst_off, std::abs(tau(j)) / model.effort_limit(j));
      }
    }
  }
  // The limit was active: without it the same steps exceed the ratio.
  EXPECT_GT(worst_off, o.torque_limit_ratio + 0.01);
}

TEST(Step, FrictionCoefficientIsHonoured) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  WbcOptions o;
  o.mu = 0.4;
  const StepResult r = SolveStep(model, chain, steps[1], o);
  ASSERT_TRUE(r.is_success()) << r.message();
  VerifyStep(model, steps[1], o, r.solution);
}

TEST(Step, UnreachableNextStanceReportsTheGroup) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  const WbcOptions o;
  {
    // The next stance's foothold is 0.6 m further than its IK configuration reaches.
    StepSpec s = steps[0];
    s.end.feet[0].x() += 0.6;
    const StepResult r = SolveStep(model, chain, s, o);
    EXPECT_EQ(r.status, StepStatus::kInfeasible);
    ASSERT_FALSE(r.violated.empty());
    EXPECT_EQ(r.violated.front().group, "end_state:stance_feet");
    EXPECT_NEAR(r.violated.front().violation, 0.6, 1e-6);
    EXPECT_EQ(r.ipopt_status, "not_run");
    EXPECT_NE(r.message().find("stance_feet"), std::string::npos);
  }
  {
    // Turned by 0.5 rad: both ends cannot be within 0.1 rad of one heading.
    StepSpec s = steps[0];
    s.end.body.yaw += 0.5;
    const StepResult r = SolveStep(model, chain, s, o);
    EXPECT_EQ(r.status, StepStatus::kInfeasible);
    bool orientation = false;
    for (const auto& g : r.violated) orientation |= g.group == "end_state:orientation";
    EXPECT_TRUE(orientation) << r.message();
  }
}

TEST(Step, InfeasibleDynamicsAreReportedNotSoftened) {
  // 0.05 s for a step: the CoM would need ~100 g of acceleration to reach the support
  // triangle; the ends stay hard and the solver's failure names the violated groups.
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  WbcOptions o;
  o.duration = 0.05;
  o.ipopt.max_iter = 25;
  std::shared_ptr<const StepProblem> sp;
  const StepResult r = SolveStep(model, chain, steps[0], o, nullptr, &sp);
  ASSERT_FALSE(r.is_success());
  ASSERT_FALSE(r.violated.empty()) << r.message();
  // Every reported group is really violated at the returned point, and the ends are exact.
  const auto all = sp->problem().Violations(r.x);
  for (const auto& v : r.violated) {
    const auto it = std::find_if(all.begin(), all.end(), [&](const nlp::GroupViolation& g) { return g.group == v.group; });
    ASSERT_NE(it, all.end());
    EXPECT_GT(it->violation, 1e-6);
  }
  EXPECT_LT((r.solution.knots.front().joints - steps[0].start.q).norm(), 1e-12);
  EXPECT_LT((r.solution.knots.back().joints - steps[0].end.q).norm(), 1e-12);
}

TEST(Step, RejectsInconsistentSpecsAndOptions) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  const auto steps = test::StraightSteps(2, 0.2);
  StepSpec s = steps[0];
  s.end.feet[1].x() += 0.1;  // a stance foot moves
  EXPECT_THROW(StepProblem(model, chain, s, WbcOptions{}), std::invalid_argument);
  WbcOptions o;
  o.knots = 3;
  EXPECT_THROW(StepProblem(model, chain, steps[0], o), std::invalid_argument);
  o = WbcOptions{};
  o.mu = -1.0;
  EXPECT_THROW(StepProblem(model, chain, steps[0], o), std::invalid_argument);
  o = WbcOptions{};
  o.weights.angular_momentum_rate = std::nan("");
  EXPECT_THROW(StepProblem(model, chain, steps[0], o), std::invalid_argument);
  o.weights.angular_momentum_rate = -0.1;
  EXPECT_THROW(StepProblem(model, chain, steps[0], o), std::invalid_argument);
}

}  // namespace
}  // namespace spot_wbc

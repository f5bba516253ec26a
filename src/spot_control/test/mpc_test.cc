// QpSolver against a brute-force active-set enumeration; the centroidal MPC's solution against
// its discrete dynamics (checked by integrating the continuous model), its constraints, the KKT
// conditions and a brute-force solve of a small case; swing feet; a disturbed state driven back.
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include "spot_control/centroidal_mpc.h"
#include "spot_control/gait_trajectory.h"
#include "spot_control/qp_solver.h"
#include "test_util.h"

namespace spot_control {
namespace {

using test::model;
using Vec12 = Eigen::Matrix<double, 12, 1>;

const JointTrajectory& Reference() {
  static const JointTrajectory traj = [] {
    const auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(2, 0.15),
                                              test::FlatKinematicsTerrain());
    EXPECT_TRUE(g.is_success()) << g.message;
    return TrajectoryFromGait(model(), g.stances);
  }();
  return traj;
}

/// A time at which `pred(in_contact)` holds for the whole of [t, t + span].
double FindTime(const std::function<bool(const std::array<bool, 4>&)>& pred, double span) {
  const JointTrajectory& r = Reference();
  for (double t = r.start_time(); t + span < r.end_time(); t += 0.01) {
    bool ok = true;
    for (double s = 0; s <= span && ok; s += 0.005) ok = pred(*r.sample(t + s).in_contact);
    if (ok) return t;
  }
  ADD_FAILURE() << "no such time in the reference";
  return r.start_time();
}

bool AllDown(const std::array<bool, 4>& c) { return c[0] && c[1] && c[2] && c[3]; }
int Count(const std::array<bool, 4>& c) { return c[0] + c[1] + c[2] + c[3]; }

// ---------------------------------------------------------------------------------------------
// Brute force: every assignment of each row to inactive / at its lower bound / at its upper
// bound; the equality-constrained QP of the active rows by a full KKT solve; kept if primal
// feasible with multipliers of the right sign. Strictly convex H: the best kept point is the
// optimum.
struct BruteForce {
  Eigen::VectorXd x;
  double objective = std::numeric_limits<double>::infinity();
  int active = 0;
};

BruteForce SolveByEnumeration(const QpProblem& p) {
  const int n = p.num_variables();
  const int m = p.num_constraints();
  const Eigen::MatrixXd C = Eigen::MatrixXd(p.C);
  BruteForce best;
  std::vector<int> state(static_cast<std::size_t>(m), 0);  // 0 inactive, 1 lower, 2 upper
  std::function<void(int, int)> rec = [&](int i, int nact) {
    if (i == m) {
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + nact, n + nact);
      Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + nact);
      K.topLeftCorner(n, n) = p.H;
      rhs.head(n) = -p.g;
      int a = 0;
      for (int r = 0; r < m; ++r) {
        if (state[static_cast<std::size_t>(r)] == 0) continue;
        K.block(n + a, 0, 1, n) = C.row(r);
        K.block(0, n + a, n, 1) = C.row(r).transpose();
        rhs[n + a] = state[static_cast<std::size_t>(r)] == 1 ? p.l[r] : p.u[r];
        ++a;
      }
      Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
      if (lu.rank() < n + nact) return;
      const Eigen::VectorXd sol = lu.solve(rhs);
      const Eigen::VectorXd x = sol.head(n);
      const Eigen::VectorXd cx = C * x;
      for (int r = 0; r < m; ++r) {
        if (cx[r] < p.l[r] - 1e-9 || cx[r] > p.u[r] + 1e-9) return;
      }
      a = 0;
      for (int r = 0; r < m; ++r) {
        const int s = state[static_cast<std::size_t>(r)];
        if (s == 0) continue;
        const double y = sol[n + a++];
        if ((s == 1 && y > 1e-9) || (s == 2 && y < -1e-9)) return;
      }
      const double f = p.Objective(x);
      if (f < best.objective) best = {x, f, nact};
      return;
    }
    state[static_cast<std::size_t>(i)] = 0;
    rec(i + 1, nact);
    if (std::isfinite(p.l[i])) {
      state[static_cast<std::size_t>(i)] = 1;
      rec(i + 1, nact + 1);
    }
    if (std::isfinite(p.u[i]) && p.u[i] > p.l[i]) {
      state[static_cast<std::size_t>(i)] = 2;
      rec(i + 1, nact + 1);
    }
    state[static_cast<std::size_t>(i)] = 0;
  };
  rec(0, 0);
  return best;
}

QpProblem RandomQp(std::mt19937& rng, int n, int m) {
  std::normal_distribution<double> N01;
  QpProblem p;
  Eigen::MatrixXd L(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) L(i, j) = N01(rng);
  p.H = L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  p.g.resize(n);
  for (int i = 0; i < n; ++i) p.g[i] = 5.0 * N01(rng);
  Eigen::MatrixXd C(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) C(i, j) = N01(rng);
  p.C = C.sparseView();
  p.l.resize(m);
  p.u.resize(m);
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {  // x = 0 is feasible: 0 in [l, u]
    const int kind = i % 3;
    p.l[i] = kind == 1 ? -inf : -std::abs(N01(rng));
    p.u[i] = kind == 2 ? inf : std::abs(N01(rng));
  }
  return p;
}

TEST(QpSolver, MatchesActiveSetEnumerationOnRandomQps) {
  std::mt19937 rng(7);
  QpSolverOptions o;
  o.eps_abs = 1e-8;
  o.eps_rel = 1e-8;
  o.max_iterations = 50000;
  QpSolver solver(o);
  int with_active = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const QpProblem p = RandomQp(rng, 3 + trial % 4, 4 + trial % 5);
    const BruteForce bf = SolveByEnumeration(p);
    ASSERT_TRUE(std::isfinite(bf.objective)) << trial;
    const QpResult r = solver.Solve(p);
    ASSERT_TRUE(r.is_success()) << trial << " " << QpStatusName(r.status);
    EXPECT_NEAR(r.objective, bf.objective, 1e-5 * (1 + std::abs(bf.objective))) << trial;
    EXPECT_LT((r.x - bf.x).lpNorm<Eigen::Infinity>(), 1e-4 * (1 + bf.x.norm())) << trial;
    with_active += bf.active > 0;
  }
  EXPECT_GE(with_active, 20);  // the bounds matter in most of them
}

TEST(QpSolver, RejectsBadInput) {
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(3);
  p.C.resize(0, 2);
  QpSolver s;
  try {
    (void)s.Solve(p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 3, got 2"), std::string::npos) << e.what();
  }
  QpSolverOptions zero;
  zero.eps_abs = 0;
  zero.eps_rel = 0;
  EXPECT_THROW(QpSolver{zero}, std::invalid_argument);
}

TEST(QpSolver, NotConvexIsAStatus) {
  QpProblem p;
  p.H = Eigen::Vector2d(1.0, -1.0).asDiagonal();
  p.g = Eigen::Vector2d::Zero();
  p.C.resize(0, 2);
  p.l.resize(0);
  p.u.resize(0);
  QpSolver s;
  EXPECT_EQ(s.Solve(p).status, QpStatus::kNotConvex);
}

// ---------------------------------------------------------------------------------------------

CentroidalState ReferenceState(const CentroidalHorizon& hz) { return hz.knots.front().state; }

/// The continuous model of the file comment, over one interval with constant forces u.
Vec12 Derivative(const CentroidalKnot& kn, double mass, double g, const Vec12& x, const Vec12& u) {
  Vec12 dx = Vec12::Zero();
  const double yaw = kn.state.rpy.z();
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  dx.segment<3>(0) = Rz.transpose() * x.segment<3>(6);
  dx.segment<3>(3) = x.segment<3>(9);
  Eigen::Vector3d torque = Eigen::Vector3d::Zero(), force = Eigen::Vector3d::Zero();
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector3d f = u.segment<3>(3 * l);
    torque += (kn.foot[static_cast<std::size_t>(l)] - kn.state.com).cross(f);
    force += f;
  }
  dx.segment<3>(6) = kn.inertia.inverse() * torque;
  dx.segment<3>(9) = force / mass + Eigen::Vector3d(0, 0, -g);
  return dx;
}

Vec12 IntegrateRk4(const CentroidalKnot& kn, double mass, double g, Vec12 x, const Vec12& u,
                   double dt, int steps) {
  const double h = dt / steps;
  for (int i = 0; i < steps; ++i) {
    const Vec12 k1 = Derivative(kn, mass, g, x, u);
    const Vec12 k2 = Derivative(kn, mass, g, x + 0.5 * h * k1, u);
    const Vec12 k3 = Derivative(kn, mass, g, x + 0.5 * h * k2, u);
    const Vec12 k4 = Derivative(kn, mass, g, x + h * k3, u);
    x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return x;
}

Vec12 Forces(const std::array<Eigen::Vector3d, 4>& f) {
  Vec12 u;
  for (int l = 0; l < 4; ++l) u.segment<3>(3 * l) = f[static_cast<std::size_t>(l)];
  return u;
}

CentroidalState Disturbed(CentroidalState s) {
  s.com += Eigen::Vector3d(0.02, -0.03, 0.01);
  s.rpy += Eigen::Vector3d(0.05, -0.04, 0.03);
  s.com_velocity += Eigen::Vector3d(0.1, 0.1, 0.0);
  s.angular_velocity += Eigen::Vector3d(-0.2, 0.1, 0.0);
  return s;
}

/// The solution obeys its discrete dynamics, which equal the continuous model integrated
/// (RK4, 200 substeps) with the forces held, and every constraint within the QP's tolerance.
TEST(CentroidalMpc, SolutionSatisfiesDynamicsAndConstraints) {
  spot_kinematics::Data data(model());
  CentroidalMpcOptions o;
  for (const double t : {FindTime(AllDown, 0.7), FindTime([](const auto& c) { return Count(c) == 3; }, 0.3)}) {
    SCOPED_TRACE(t);
    const CentroidalHorizon hz = CentroidalHorizonFromTrajectory(model(), data, Reference(), t, o);
    CentroidalMpc mpc(model().total_mass, o);
    const CentroidalMpcResult r = mpc.Solve(Disturbed(ReferenceState(hz)), hz);
    ASSERT_EQ(r.status, MpcStatus::kSolved);
    ASSERT_EQ(r.states.size(), hz.knots.size());
    for (int k = 0; k < o.horizon; ++k) {
      const auto K = static_cast<std::size_t>(k);
      const Vec12 next = IntegrateRk4(hz.knots[K], model().total_mass, o.gravity,
                                      r.states[K].vector(), Forces(r.forces[K]), o.dt, 200);
      EXPECT_LT((next - r.states[K + 1].vector()).lpNorm<Eigen::Infinity>(), 1e-9) << k;
      // Constraints: the QP's stated tolerance eps_abs + eps_rel * max(|C x|, |z|) <= 0.06 N.
      const double tol = o.qp.eps_abs + o.qp.eps_rel * o.max_normal_force + 1e-9;
      for (int l = 0; l < 4; ++l) {
        const Eigen::Vector3d& f = r.forces[K][static_cast<std::size_t>(l)];
        if (!hz.knots[K].contact[static_cast<std::size_t>(l)]) continue;
        EXPECT_GE(f.z(), o.min_normal_force - tol) << k << " " << l;
        EXPECT_LE(f.z(), o.max_normal_force + tol) << k << " " << l;
        EXPECT_LE(std::abs(f.x()), o.mu * f.z() + 2 * tol) << k << " " << l;
        EXPECT_LE(std::abs(f.y()), o.mu * f.z() + 2 * tol) << k << " " << l;
      }
    }
    // The constant part and the QP's objective add up to the cost recomputed from the states.
    double cost = 0;
    Vec12 q;
    q << o.weight_rpy, o.weight_com, o.weight_angular_velocity, o.weight_com_velocity;
    for (int k = 1; k <= o.horizon; ++k) {
      const Vec12 e = r.states[static_cast<std::size_t>(k)].vector() -
                      hz.knots[static_cast<std::size_t>(k)].state.vector();
      cost += e.dot(q.cwiseProduct(e)) * (k == o.horizon ? o.terminal_weight : 1.0);
    }
    for (int k = 0; k < o.horizon; ++k) {
      for (int l = 0; l < 4; ++l) {
        const auto K = static_cast<std::size_t>(k);
        const auto L = static_cast<std::size_t>(l);
        if (hz.knots[K].contact[L]) cost += o.force_weight * (r.forces[K][L] - hz.knots[K].force[L]).squaredNorm();
      }
    }
    EXPECT_NEAR(r.cost, cost, 1e-6 * cost);
  }
}

TEST(CentroidalMpc, SwingFeetGetZeroForce) {
  spot_kinematics::Data data(model());
  CentroidalMpcOptions o;
  const double t = FindTime([](const auto& c) { return Count(c) == 3; }, 0.2);
  const CentroidalHorizon hz = CentroidalHorizonFromTrajectory(model(), data, Reference(), t, o);
  CentroidalMpc mpc(model().total_mass, o);
  const CentroidalMpcResult r = mpc.Solve(Disturbed(ReferenceState(hz)), hz);
  ASSERT_TRUE(r.is_success());
  int swing_intervals = 0, stance = 0;
  for (int k = 0; k < o.horizon; ++k) {
    const auto K = static_cast<std::size_t>(k);
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (int l = 0; l < 4; ++l) {
      const auto L = static_cast<std::size_t>(l);
      if (!hz.knots[K].contact[L]) {
        EXPECT_EQ(r.forces[K][L], Eigen::Vector3d::Zero()) << k << " " << l;
        ++swing_intervals;
      } else {
        ++stance;
        EXPECT_GE(r.forces[K][L].z(), o.min_normal_force - 0.1);
      }
      total += r.forces[K][L];
    }
    // The stance feet carry the robot (within what the disturbance asks).
    EXPECT_NEAR(total.z(), model().total_mass * o.gravity, 0.5 * model().total_mass * o.gravity) << k;
  }
  EXPECT_GE(swing_intervals, 4);
  EXPECT_EQ(r.variables, 3 * stance);
  EXPECT_EQ(r.constraints, 5 * stance);
}

/// The KKT conditions of the MPC's QP at the returned point and multipliers, at tight tolerances:
/// stationarity, primal feasibility, dual sign and complementarity.
TEST(CentroidalMpc, KktConditionsHold) {
  spot_kinematics::Data data(model());
  CentroidalMpcOptions o;
  o.qp.eps_abs = 1e-6;
  o.qp.eps_rel = 1e-7;
  o.qp.max_iterations = 100000;
  o.max_normal_force = 200.0;  // so that some bounds bind
  const double t = FindTime([](const auto& c) { return Count(c) == 3; }, 0.3);
  const CentroidalHorizon hz = CentroidalHorizonFromTrajectory(model(), data, Reference(), t, o);
  CentroidalMpc mpc(model().total_mass, o);
  CentroidalState x0 = Disturbed(ReferenceState(hz));
  x0.com_velocity.y() += 0.5;
  const CentroidalMpcResult r = mpc.Solve(x0, hz);
  ASSERT_EQ(r.status, MpcStatus::kSolved);
  const QpProblem& p = mpc.last_qp();
  const QpResult& qr = mpc.last_qp_result();
  const Eigen::VectorXd stat = p.H * qr.x + p.g + p.C.transpose() * qr.y;
  EXPECT_LT(stat.lpNorm<Eigen::Infinity>(), 1e-6 * (1 + p.g.lpNorm<Eigen::Infinity>()));
  const Eigen::VectorXd cx = p.C * qr.x;
  int active = 0;
  for (int i = 0; i < p.num_constraints(); ++i) {
    EXPECT_GE(cx[i], p.l[i] - 1e-4) << i;
    EXPECT_LE(cx[i], p.u[i] + 1e-4) << i;
    if (qr.y[i] > 1e-3) {
      EXPECT_NEAR(cx[i], p.u[i], 1e-4) << i;
      ++active;
    }
    if (qr.y[i] < -1e-3) {
      EXPECT_NEAR(cx[i], p.l[i], 1e-4) << i;
      ++active;
    }
  }
  EXPECT_GT(active, 0);
}

/// A horizon of one interval with three stance feet (9 forces, 15 rows): the MPC's QP solved by
/// enumerating every active set agrees with the ADMM solution.
TEST(CentroidalMpc, MatchesBruteForceOnASmallCase) {
  spot_kinematics::Data data(model());
  CentroidalMpcOptions o;
  o.horizon = 1;
  o.max_normal_force = 250.0;
  o.qp.eps_abs = 1e-7;
  o.qp.eps_rel = 1e-8;
  o.qp.max_iterations = 100000;
  const double t = FindTime([](const auto& c) { return Count(c) == 3; }, 0.1);
  const CentroidalHorizon hz = CentroidalHorizonFromTrajectory(model(), data, Reference(), t, o);
  CentroidalMpc mpc(model().total_mass, o);
  CentroidalState x0 = Disturbed(ReferenceState(hz));
  x0.com_velocity += Eigen::Vector3d(0.3, 0.6, 0.0);  // asks for more than the pyramid gives
  const CentroidalMpcResult r = mpc.Solve(x0, hz);
  ASSERT_EQ(r.status, MpcStatus::kSolved);
  ASSERT_EQ(r.variables, 9);
  const BruteForce bf = SolveByEnumeration(mpc.last_qp());
  ASSERT_TRUE(std::isfinite(bf.objective));
  EXPECT_GE(bf.active, 1);
  EXPECT_NEAR(mpc.last_qp_result().objective, bf.objective, 1e-6 * std::abs(bf.objective) + 1e-6);
  EXPECT_LT((mpc.last_qp_result().x - bf.x).lpNorm<Eigen::Infinity>(), 1e-3);  // N
}

/// Closed loop on the model itself: from a disturbed state, re-solving every 20 ms and holding
/// the first forces (RK4 of the continuous model, lever arms at the actual CoM), the error to
/// the reference shrinks; holding the reference's own forces instead, it does not.
TEST(CentroidalMpc, DrivesADisturbedStateBackToTheReference) {
  spot_kinematics::Data data(model());
  CentroidalMpcOptions o;
  const double t0 = FindTime(AllDown, 1.5);
  auto run = [&](bool use_mpc) {
    CentroidalMpc mpc(model().total_mass, o);
    CentroidalHorizon hz = CentroidalHorizonFromTrajectory(model(), data, Reference(), t0, o);
    Vec12 x = Disturbed(ReferenceState(hz)).vector();
    Vec12 w;
    w << 1, 1, 1, 10, 10, 10, 0.1, 0.1, 0.1, 1, 1, 1;  // rad, 0.1 m, 10 rad/s, 1 m/s
    auto error = [&](const CentroidalHorizon& h) {
      return (x - h.knots.front().state.vector()).cwiseProduct(w).norm();
    };
    const double e0 = error(hz);
    const double period = 0.02;
    for (int i = 0; i < 50; ++i) {  // 1 s
      hz = CentroidalHorizonFromTrajectory(model(), data, Reference(), t0 + i * period, o);
      CentroidalState s;
      s.rpy = x.segment<3>(0);
      s.com = x.segment<3>(3);
      s.angular_velocity = x.segment<3>(6);
      s.com_velocity = x.segment<3>(9);
      std::array<Eigen::Vector3d, 4> f = hz.knots.front().force;
      if (use_mpc) {
        const CentroidalMpcResult r = mpc.Solve(s, hz);
        EXPECT_TRUE(r.is_success());
        f = r.forces.front();
      }
      CentroidalKnot actual = hz.knots.front();
      actual.state.com = x.segment<3>(3);  // the true lever arms
      x = IntegrateRk4(actual, model().total_mass, o.gravity, x, Forces(f), period, 20);
    }
    hz = CentroidalHorizonFromTrajectory(model(), data, Reference(), t0 + 1.0, o);
    return error(hz) / e0;
  };
  const double with_mpc = run(true);
  const double open_loop = run(false);
  EXPECT_LT(with_mpc, 0.3);
  EXPECT_GT(open_loop, 1.0);
}

/// Along 1.5 s of the reference, solved every 20 ms from a disturbed state as in the tracker:
/// warm starts take fewer ADMM iterations in all than cold ones, and where both polish, the
/// forces agree.
TEST(CentroidalMpc, WarmStartCutsIterations) {
  spot_kinematics::Data data(model());
  CentroidalMpcOptions warm_o;
  CentroidalMpcOptions cold_o;
  cold_o.warm_start = false;
  const double t0 = FindTime(AllDown, 0.5) ;
  CentroidalMpc warm(model().total_mass, warm_o), cold(model().total_mass, cold_o);
  int warm_iterations = 0, cold_iterations = 0, compared = 0;
  for (int i = 0; i < 75; ++i) {
    const CentroidalHorizon hz =
        CentroidalHorizonFromTrajectory(model(), data, Reference(), t0 + 0.02 * i, warm_o);
    CentroidalState x = ReferenceState(hz);
    const double s = std::sin(0.3 * i);
    x.com += Eigen::Vector3d(0.01 * s, -0.015 * s, 0.005);
    x.rpy += Eigen::Vector3d(0.02 * s, 0.01, -0.01 * s);
    x.com_velocity += Eigen::Vector3d(0.03, 0.05 * s, 0.0);
    const CentroidalMpcResult w = warm.Solve(x, hz);
    const CentroidalMpcResult c = cold.Solve(x, hz);
    ASSERT_EQ(w.status, MpcStatus::kSolved) << i;
    ASSERT_EQ(c.status, MpcStatus::kSolved) << i;
    EXPECT_EQ(w.warm_started, i > 0);
    EXPECT_FALSE(c.warm_started);
    warm_iterations += w.qp_iterations;
    cold_iterations += c.qp_iterations;
    if (w.qp_polished && c.qp_polished) {
      ++compared;
      EXPECT_LT((Forces(w.forces[0]) - Forces(c.forces[0])).lpNorm<Eigen::Infinity>(), 1e-3) << i;  // N
    }
  }
  EXPECT_LT(warm_iterations, cold_iterations);
  EXPECT_GE(compared, 40);
}

TEST(CentroidalMpc, RejectsBadOptionsAndHorizons) {
  CentroidalMpcOptions o;
  o.horizon = 0;
  EXPECT_THROW(CentroidalMpc(50.0, o), std::invalid_argument);
  o = {};
  o.max_normal_force = o.min_normal_force;
  EXPECT_THROW(CentroidalMpc(50.0, o), std::invalid_argument);
  EXPECT_THROW(CentroidalMpc(0.0, CentroidalMpcOptions{}), std::invalid_argument);
  CentroidalMpc mpc(50.0);
  CentroidalHorizon hz;
  hz.knots.resize(3);
  try {
    (void)mpc.Solve(CentroidalState{}, hz);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 17, got 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace spot_control

#include "spot_control/centroidal_mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/SparseCore>
#include <spot_kinematics/kinematics.h>

#include "wall_seconds.h"

namespace spot_control {

namespace {

using Clock = std::chrono::steady_clock;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;

using internal::Seconds;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

Eigen::Vector3d Rpy(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)),
          std::atan2(R(1, 0), R(0, 0))};
}

double WrapNear(double angle, double reference) {
  return reference + std::remainder(angle - reference, 2.0 * M_PI);
}

void CheckOptions(const CentroidalMpcOptions& o) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("CentroidalMpcOptions: " + what);
  };
  if (o.horizon < 1) bad("horizon must be >= 1");
  if (!(o.dt > 0) || !std::isfinite(o.dt)) bad("dt must be finite and > 0");
  if (!(o.mu > 0) || !std::isfinite(o.mu)) bad("mu must be finite and > 0");
  if (!(o.min_normal_force >= 0) || !(o.max_normal_force > o.min_normal_force) ||
      !std::isfinite(o.max_normal_force)) {
    bad("need 0 <= min_normal_force < max_normal_force < infinity");
  }
  if (!(o.gravity > 0) || !std::isfinite(o.gravity)) bad("gravity must be finite and > 0");
  for (const Eigen::Vector3d* w : {&o.weight_rpy, &o.weight_com, &o.weight_angular_velocity,
                                   &o.weight_com_velocity}) {
    if (!w->allFinite() || (w->array() < 0).any()) bad("state weights must be finite and >= 0");
  }
  if (!(o.terminal_weight >= 0) || !std::isfinite(o.terminal_weight)) bad("terminal_weight must be >= 0");
  if (!(o.force_weight > 0) || !std::isfinite(o.force_weight)) bad("force_weight must be > 0");
}

}  // namespace

Eigen::Matrix<double, 12, 1> CentroidalState::vector() const {
  Vector12 x;
  x << rpy, com, angular_velocity, com_velocity;
  return x;
}

CentroidalDiscreteModel DiscretizeCentroidal(const CentroidalKnot& knot, double mass,
                                             double gravity, double dt) {
  Matrix12 Ac = Matrix12::Zero();
  const double yaw = knot.state.rpy.z();
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Ac.block<3, 3>(0, 6) = Rz.transpose();
  Ac.block<3, 3>(3, 9).setIdentity();
  Matrix12 Bc = Matrix12::Zero();
  const Eigen::Matrix3d I_inv = knot.inertia.inverse();
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector3d r = knot.foot[static_cast<std::size_t>(l)] - knot.state.com;
    Bc.block<3, 3>(6, 3 * l) = I_inv * Skew(r);
    Bc.block<3, 3>(9, 3 * l) = Eigen::Matrix3d::Identity() / mass;
  }
  Vector12 gc = Vector12::Zero();
  gc(11) = -gravity;
  const Matrix12 G = Matrix12::Identity() * dt + Ac * (0.5 * dt * dt);  // int_0^dt exp(A s) ds
  CentroidalDiscreteModel m;
  m.A = Matrix12::Identity() + Ac * dt;  // exp(A dt), A^2 = 0
  m.B = G * Bc;
  m.d = G * gc;
  return m;
}

CentroidalState CentroidalStateOf(const spot_kinematics::Model& model, spot_kinematics::Data& data,
                                  const Eigen::Isometry3d& base, const spot_kinematics::Vector12d& q,
                                  const Eigen::Matrix<double, 18, 1>& v) {
  spot_kinematics::ComputeKinematics(model, data, base, q);
  CentroidalState s;
  s.rpy = Rpy(base.linear());
  s.com = data.com;
  s.angular_velocity = v.segment<3>(3);
  s.com_velocity = data.com_jacobian * v;
  return s;
}

CentroidalHorizon CentroidalHorizonFromTrajectory(const spot_kinematics::Model& model,
                                                  spot_kinematics::Data& data,
                                                  const JointTrajectory& ref, double t0,
                                                  const CentroidalMpcOptions& o) {
  CheckOptions(o);
  if (ref.base.empty()) {
    throw std::invalid_argument("CentroidalHorizonFromTrajectory: the reference has no base poses");
  }
  const double h = 0.005;  // s, central differences
  const double weight = model.total_mass * o.gravity;
  CentroidalHorizon hz;
  hz.start_time = t0;
  hz.knots.resize(static_cast<std::size_t>(o.horizon) + 1);
  double prev_yaw = 0.0;
  for (int k = 0; k <= o.horizon; ++k) {
    CentroidalKnot& kn = hz.knots[static_cast<std::size_t>(k)];
    const double t = t0 + k * o.dt;
    const TrajectorySample s = ref.sample(t);
    const TrajectorySample sm = ref.sample(t - h);
    const TrajectorySample sp = ref.sample(t + h);
    const Eigen::Vector3d cm = spot_kinematics::CenterOfMass(model, data, *sm.base, sm.q);
    const Eigen::Vector3d cp = spot_kinematics::CenterOfMass(model, data, *sp.base, sp.q);
    kn.state.com = spot_kinematics::CenterOfMass(model, data, *s.base, s.q);
    kn.inertia = spot_kinematics::ComputeCentroidalMap(model, data).block<3, 3>(3, 3);
    kn.state.rpy = Rpy(s.base->linear());
    if (k > 0) kn.state.rpy.z() = WrapNear(kn.state.rpy.z(), prev_yaw);
    prev_yaw = kn.state.rpy.z();
    kn.state.com_velocity = (cp - cm) / (2 * h);
    const Eigen::AngleAxisd dR(sp.base->linear() * sm.base->linear().transpose());
    kn.state.angular_velocity = dR.angle() * dR.axis() / (2 * h);
    // The interval's contacts, contact points and forces at its midpoint.
    const TrajectorySample mid = ref.sample(t + 0.5 * o.dt);
    const auto& feet = spot_kinematics::FootPositions(model, data, *mid.base, mid.q);
    int stance = 0;
    for (int l = 0; l < 4; ++l) {
      const auto L = static_cast<std::size_t>(l);
      kn.contact[L] = !mid.in_contact || (*mid.in_contact)[L];
      kn.foot[L] = feet[L] - model.foot_radius * Eigen::Vector3d::UnitZ();
      stance += kn.contact[L] ? 1 : 0;
    }
    for (int l = 0; l < 4; ++l) {
      const auto L = static_cast<std::size_t>(l);
      if (mid.contact_force) {
        kn.force[L] = kn.contact[L] ? (*mid.contact_force)[L] : Eigen::Vector3d::Zero();
      } else {
        kn.force[L] = kn.contact[L] && stance > 0 ? Eigen::Vector3d(0, 0, weight / stance)
                                                  : Eigen::Vector3d::Zero();
      }
    }
  }
  return hz;
}

CentroidalMpc::CentroidalMpc(double mass, const CentroidalMpcOptions& options)
    : mass_(mass), options_(options), solver_(options.qp) {
  if (!(mass > 0) || !std::isfinite(mass)) throw std::invalid_argument("CentroidalMpc: mass must be > 0");
  CheckOptions(options);
}

void CentroidalMpc::Reset() {
  previous_start_.reset();
  previous_forces_.clear();
  previous_contact_.clear();
  previous_duals_.clear();
}

CentroidalMpcResult CentroidalMpc::Solve(const CentroidalState& x0_in, const CentroidalHorizon& hz) {
  const auto t_start = Clock::now();
  const CentroidalMpcOptions& o = options_;
  const int N = o.horizon;
  if (static_cast<int>(hz.knots.size()) != N + 1) {
    throw std::invalid_argument("CentroidalMpc::Solve: horizon knots expected " +
                                std::to_string(N + 1) + ", got " + std::to_string(hz.knots.size()));
  }
  CentroidalState x0s = x0_in;
  x0s.rpy.z() = WrapNear(x0s.rpy.z(), hz.knots.front().state.rpy.z());
  const Vector12 x0 = x0s.vector();

  // Variables: stance feet of each interval.
  std::vector<std::array<int, 4>> offset(static_cast<std::size_t>(N));
  std::vector<int> interval_offset(static_cast<std::size_t>(N) + 1, 0);
  int n = 0;
  for (int k = 0; k < N; ++k) {
    interval_offset[static_cast<std::size_t>(k)] = n;
    for (int l = 0; l < 4; ++l) {
      const bool c = hz.knots[static_cast<std::size_t>(k)].contact[static_cast<std::size_t>(l)];
      offset[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)] = c ? n : -1;
      if (c) n += 3;
    }
  }
  interval_offset[static_cast<std::size_t>(N)] = n;
  const int m = 5 * n / 3;

  // Discrete models and the condensed prediction X = Su U + xf.
  std::vector<CentroidalDiscreteModel> models(static_cast<std::size_t>(N));
  for (int k = 0; k < N; ++k) {
    models[static_cast<std::size_t>(k)] =
        DiscretizeCentroidal(hz.knots[static_cast<std::size_t>(k)], mass_, o.gravity, o.dt);
  }
  Eigen::MatrixXd Su = Eigen::MatrixXd::Zero(12 * N, n);
  Eigen::VectorXd xf(12 * N);
  Vector12 xprev = x0;
  for (int k = 0; k < N; ++k) {
    const CentroidalDiscreteModel& md = models[static_cast<std::size_t>(k)];
    const int cols_before = interval_offset[static_cast<std::size_t>(k)];
    if (k > 0 && cols_before > 0) {
      Su.block(12 * k, 0, 12, cols_before).noalias() = md.A * Su.block(12 * (k - 1), 0, 12, cols_before);
    }
    for (int l = 0; l < 4; ++l) {
      const int off = offset[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)];
      if (off >= 0) Su.block<12, 3>(12 * k, off) = md.B.block<12, 3>(0, 3 * l);
    }
    const Vector12 xk = md.A * xprev + md.d;
    xf.segment<12>(12 * k) = xk;
    xprev = xk;
  }
  // Weights and the reference.
  Vector12 q_diag;
  q_diag << o.weight_rpy, o.weight_com, o.weight_angular_velocity, o.weight_com_velocity;
  Eigen::VectorXd qbar(12 * N), err(12 * N);
  for (int k = 1; k <= N; ++k) {
    qbar.segment<12>(12 * (k - 1)) = q_diag * (k == N ? o.terminal_weight : 1.0);
    err.segment<12>(12 * (k - 1)) =
        xf.segment<12>(12 * (k - 1)) - hz.knots[static_cast<std::size_t>(k)].state.vector();
  }
  Eigen::VectorXd uref(n);
  for (int k = 0; k < N; ++k) {
    for (int l = 0; l < 4; ++l) {
      const int off = offset[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)];
      if (off >= 0) uref.segment<3>(off) = hz.knots[static_cast<std::size_t>(k)].force[static_cast<std::size_t>(l)];
    }
  }
  // H = 2 (Su' Q Su + R), block by block over the lower-triangular structure of Su: interval
  // j's columns are zero above row block j.
  const Eigen::MatrixXd W = qbar.cwiseSqrt().asDiagonal() * Su;
  qp_.H.setZero(n, n);
  for (int j = 0; j < N; ++j) {
    const int oj = interval_offset[static_cast<std::size_t>(j)];
    const int nj = interval_offset[static_cast<std::size_t>(j) + 1] - oj;
    if (nj == 0) continue;
    for (int i = 0; i <= j; ++i) {
      const int oi = interval_offset[static_cast<std::size_t>(i)];
      const int ni = interval_offset[static_cast<std::size_t>(i) + 1] - oi;
      if (ni == 0) continue;
      const int r0 = 12 * j;
      const int rows = 12 * N - r0;
      qp_.H.block(oi, oj, ni, nj).noalias() =
          2.0 * W.block(r0, oi, rows, ni).transpose() * W.block(r0, oj, rows, nj);
      if (i != j) qp_.H.block(oj, oi, nj, ni) = qp_.H.block(oi, oj, ni, nj).transpose();
    }
  }
  // The objective is divided by 2 force_weight, so that its gradient is in newtons of force
  // error (the solver's tolerances then read in N: internal forces between the feet, which
  // only the force term sees, are otherwise left 20 N apart at eps_abs 1e-3, measured).
  const double scale = 1.0 / (2.0 * o.force_weight);
  qp_.H *= scale;
  qp_.H.diagonal().array() += 1.0;
  qp_.g = Su.transpose() * qbar.cwiseProduct(err) / o.force_weight - uref;
  const double constant = err.dot(qbar.cwiseProduct(err)) + o.force_weight * uref.squaredNorm();
  // Constraints: per stance foot f_z bounds, f_x -/+ mu f_z, f_y -/+ mu f_z.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<std::size_t>(9 * n / 3));
  qp_.l.resize(m);
  qp_.u.resize(m);
  for (int v = 0, row = 0; v < n; v += 3, row += 5) {
    trip.emplace_back(row, v + 2, 1.0);
    qp_.l[row] = o.min_normal_force;
    qp_.u[row] = o.max_normal_force;
    for (int a = 0; a < 2; ++a) {
      trip.emplace_back(row + 1 + 2 * a, v + a, 1.0);
      trip.emplace_back(row + 1 + 2 * a, v + 2, -o.mu);
      qp_.l[row + 1 + 2 * a] = -inf;
      qp_.u[row + 1 + 2 * a] = 0.0;
      trip.emplace_back(row + 2 + 2 * a, v + a, 1.0);
      trip.emplace_back(row + 2 + 2 * a, v + 2, o.mu);
      qp_.l[row + 2 + 2 * a] = 0.0;
      qp_.u[row + 2 + 2 * a] = inf;
    }
  }
  qp_.C.resize(m, n);
  qp_.C.setFromTriplets(trip.begin(), trip.end());

  // Warm start: the previous solution at the same times (zero-order hold).
  CentroidalMpcResult res;
  Eigen::VectorXd xw = uref, yw = Eigen::VectorXd::Zero(m);
  const bool warm = o.warm_start && previous_start_.has_value();
  if (warm) {
    for (int k = 0; k < N; ++k) {
      const double t = hz.start_time + (k + 0.5) * o.dt;
      const double jf = std::floor((t - *previous_start_) / o.dt);
      if (!(jf >= 0 && jf < static_cast<double>(previous_forces_.size()))) continue;
      const auto j = static_cast<std::size_t>(jf);
      for (int l = 0; l < 4; ++l) {
        const auto L = static_cast<std::size_t>(l);
        const int off = offset[static_cast<std::size_t>(k)][L];
        if (off < 0 || !previous_contact_[j][L]) continue;
        xw.segment<3>(off) = previous_forces_[j][L];
        yw.segment<5>(5 * off / 3) = previous_duals_[j][L];
      }
    }
  }
  res.warm_started = warm;
  res.build_time = Seconds(t_start, Clock::now());
  qp_result_ = solver_.Solve(qp_, &xw, &yw);
  res.solve_time = qp_result_.solve_time;
  res.variables = n;
  res.constraints = m;
  res.qp_iterations = qp_result_.iterations;
  res.qp_factorizations = qp_result_.factorizations;
  res.qp_polished = qp_result_.polished;
  res.primal_residual = qp_result_.primal_residual;
  res.dual_residual = qp_result_.dual_residual;
  if (qp_result_.status == QpStatus::kNotConvex) {
    res.status = MpcStatus::kFailed;
    Reset();
    res.total_time = Seconds(t_start, Clock::now());
    return res;
  }
  res.status = qp_result_.is_success() ? MpcStatus::kSolved : MpcStatus::kInaccurate;
  res.cost = qp_result_.objective / scale + constant;
  res.forces.assign(static_cast<std::size_t>(N), {});
  previous_contact_.assign(static_cast<std::size_t>(N), {});
  previous_duals_.assign(static_cast<std::size_t>(N), {});
  for (int k = 0; k < N; ++k) {
    for (int l = 0; l < 4; ++l) {
      const auto K = static_cast<std::size_t>(k);
      const auto L = static_cast<std::size_t>(l);
      const int off = offset[K][L];
      res.forces[K][L] = off >= 0 ? Eigen::Vector3d(qp_result_.x.segment<3>(off)) : Eigen::Vector3d::Zero();
      previous_contact_[K][L] = off >= 0;
      previous_duals_[K][L] = off >= 0 ? Eigen::Matrix<double, 5, 1>(qp_result_.y.segment<5>(5 * off / 3))
                                       : Eigen::Matrix<double, 5, 1>::Zero();
    }
  }
  previous_forces_ = res.forces;
  previous_start_ = hz.start_time;
  // Predicted states by the discrete dynamics.
  res.states.resize(static_cast<std::size_t>(N) + 1);
  res.states[0] = x0s;
  Vector12 x = x0;
  for (int k = 0; k < N; ++k) {
    Vector12 u = Vector12::Zero();
    for (int l = 0; l < 4; ++l) u.segment<3>(3 * l) = res.forces[static_cast<std::size_t>(k)][static_cast<std::size_t>(l)];
    const CentroidalDiscreteModel& md = models[static_cast<std::size_t>(k)];
    x = md.A * x + md.B * u + md.d;
    CentroidalState& s = res.states[static_cast<std::size_t>(k) + 1];
    s.rpy = x.segment<3>(0);
    s.com = x.segment<3>(3);
    s.angular_velocity = x.segment<3>(6);
    s.com_velocity = x.segment<3>(9);
  }
  res.total_time = Seconds(t_start, Clock::now());
  return res;
}

}  // namespace spot_control

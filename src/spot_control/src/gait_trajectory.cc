#include "spot_control/gait_trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <spot_kinematics/data.h>
#include <spot_kinematics/inverse_kinematics.h>
#include <spot_kinematics/kinematics.h>

namespace spot_control {
namespace {

using spot_kinematics::BodyPose;
using spot_kinematics::kNumLegs;
using spot_kinematics::LegIndex;
using spot_kinematics::Vector12d;
using Feet = std::array<Eigen::Vector3d, kNumLegs>;

struct Phase {
  double t0 = 0.0, duration = 0.0;
  BodyPose body0, body1;
  Feet feet0{}, feet1{};           // contact points at the start / end
  int swing = -1;                  // leg index swinging in this phase, -1 none
  int unloading = -1, loading = -1;  // legs whose weight ramps down / up in this phase
  int weights_zero = -1;           // leg carrying no weight (still in contact)
  Eigen::Vector2d bulge = Eigen::Vector2d::Zero();  // swing: outward offset at mid-swing (world)
  double lift = 0.0;               // swing: apex lift above the straight path (m)
  Vector12d q0 = Vector12d::Zero(), q1 = Vector12d::Zero();  // joint-space fallback ends
};

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

BodyPose LerpBody(const BodyPose& a, const BodyPose& b, double s) {
  BodyPose p;
  p.xyz = (1 - s) * a.xyz + s * b.xyz;
  p.yaw = a.yaw + s * WrapAngle(b.yaw - a.yaw);
  return p;
}

/// Distance from p to the segment ab (x-y).
double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double t = e.squaredNorm() > 0 ? std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * e - p).norm();
}

}  // namespace

Eigen::Vector2d SwingBulge(const std::array<Eigen::Vector3d, 4>& feet_before,
                           const std::array<Eigen::Vector3d, 4>& feet_after, Leg swing,
                           const spot_kinematics::BodyPose& body, double clearance,
                           double max_bulge) {
  if (!(clearance > 0) || !(max_bulge > 0)) return Eigen::Vector2d::Zero();
  const int L = LegIndex(swing);
  const bool left = swing == Leg::kFrontLeft || swing == Leg::kRearLeft;
  const Eigen::Vector2d lateral(-std::sin(body.yaw), std::cos(body.yaw));  // body +y, world
  const Eigen::Vector2d out = left ? lateral : Eigen::Vector2d(-lateral);
  const Eigen::Vector2d a = feet_before[static_cast<std::size_t>(L)].head<2>();
  const Eigen::Vector2d b = feet_after[static_cast<std::size_t>(L)].head<2>();
  double need = 0.0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (l == L) continue;
    const Eigen::Vector2d p = feet_before[static_cast<std::size_t>(l)].head<2>();
    // Only feet on the path's inner side: bulging outward moves away from them.
    const double side = (p - 0.5 * (a + b)).dot(out);
    if (side > 0.0) continue;
    need = std::max(need, clearance - SegmentDistance(p, a, b));
  }
  return std::min(need, max_bulge) * out;
}

double MinJerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

Eigen::Vector3d SwingContactPoint(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector2d& bulge, double lift, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double s = MinJerk(u);
  Eigen::Vector3d c = a + s * (b - a);
  c.z() += lift * 64.0 * std::pow(u * (1.0 - u), 3);
  c.head<2>() += 16.0 * std::pow(u * (1.0 - u), 2) * bulge;
  return c;
}

namespace {

/// The smallest clearance of the swing leg L over the interior knots of a swing from a to b
/// (contact points) with the body at `base`, the other legs at q_other (see
/// GaitTrajectoryOptions::swing_terrain_clearance); -infinity if the leg's IK fails at a knot.
double SwingClearance(const spot_kinematics::Model& model, spot_kinematics::Data& data,
                      const Eigen::Isometry3d& base, const Eigen::Vector3d& a,
                      const Eigen::Vector3d& b, const Eigen::Vector2d& bulge, double lift, int L,
                      const Vector12d& q_other, const SwingTerrain& terrain, int knots) {
  const auto leg = spot_kinematics::kAllLegs[static_cast<std::size_t>(L)];
  const Eigen::Vector3d c0 = spot_kinematics::FootTargetFromContact(model, a);
  const Eigen::Vector3d c1 = spot_kinematics::FootTargetFromContact(model, b);
  const Eigen::Isometry3d inv = base.inverse();
  double m = std::numeric_limits<double>::infinity();
  Vector12d q = q_other;
  // The stones higher than the swing's lower end (kHigherStoneStep): the leg, lifted from and
  // set down on stones no higher than its ends, stays above the others (its lower leg 2-4 cm
  // above the stone it stands on at the ends, inside the contact zones). Counting every stone
  // raised 20-25 swings on a flat field for nothing (docs/benchmarks_spot_sim.md).
  spot_kinematics::Terrain higher;
  for (const auto& s : terrain.terrain->stones) {
    if (s.z > std::min(a.z(), b.z()) + kHigherStoneStep) higher.stones.push_back(s);
  }
  for (int i = 1; i < knots; ++i) {
    const double u = static_cast<double>(i) / knots;
    const Eigen::Vector3d c =
        spot_kinematics::FootTargetFromContact(model, SwingContactPoint(a, b, bulge, lift, u));
    const auto r = spot_kinematics::LegInverseKinematics(model, leg, inv * c);
    // Out of reach or beyond a joint limit: the reference would interpolate the leg in joint
    // space there, on no checked path.
    if (!r.is_success()) return -std::numeric_limits<double>::infinity();
    // Within the contact zone the leg is in (about) its stance configuration, which no lift
    // changes (its lower leg stands 2-4 cm clear of flat ground).
    if ((c - c0).norm() < kSwingFootContactZone || (c - c1).norm() < kSwingFootContactZone) continue;
    if (higher.stones.empty()) continue;
    q.segment<3>(3 * L) = r.q;
    spot_kinematics::ForwardKinematics(model, data, base, q);
    const auto lc = spot_kinematics::ComputeLegClearance(model, data, *terrain.shapes, leg, higher, 0.2);
    m = std::min({m, lc.legs(), lc.foot});
  }
  return m;
}

/// The smallest upper/lower-leg clearance of the legs other than `skip` (-1: none) at q.
double StanceLegClearance(const spot_kinematics::Model& model, spot_kinematics::Data& data,
                          const Eigen::Isometry3d& base, const Vector12d& q, int skip,
                          const SwingTerrain& terrain) {
  spot_kinematics::ForwardKinematics(model, data, base, q);
  double m = std::numeric_limits<double>::infinity();
  for (int l = 0; l < kNumLegs; ++l) {
    if (l == skip) continue;
    m = std::min(m, spot_kinematics::ComputeLegClearance(model, data, *terrain.shapes,
                                                  spot_kinematics::kAllLegs[static_cast<std::size_t>(l)],
                                                  *terrain.terrain, 0.2)
                        .legs());
  }
  return m;
}

/// The smallest upper/lower-leg clearance of the four legs at the configuration of the last
/// ForwardKinematics (or ComputeKinematics) on `data`, each leg against the stones higher than
/// its own foothold `feet` (contact points) by more than kHigherStoneStep; +infinity if no
/// stone is higher.
double HigherStoneLegClearance(const spot_kinematics::Model& model, const spot_kinematics::Data& data,
                               const std::array<Eigen::Vector3d, 4>& feet,
                               const SwingTerrain& terrain) {
  double m = std::numeric_limits<double>::infinity();
  spot_kinematics::Terrain higher;
  for (int l = 0; l < kNumLegs; ++l) {
    const auto I = static_cast<std::size_t>(l);
    higher.stones.clear();
    for (const auto& s : terrain.terrain->stones) {
      if (s.z > feet[I].z() + kHigherStoneStep) higher.stones.push_back(s);
    }
    if (higher.stones.empty()) continue;
    m = std::min(m, spot_kinematics::ComputeLegClearance(model, data, *terrain.shapes,
                                                         spot_kinematics::kAllLegs[I], higher, 0.2)
                        .legs());
  }
  return m;
}

JointTrajectory TrajectoryFromGaitImpl(const spot_kinematics::Model& model,
                                       const std::vector<spot_kinematics::Stance>& stances,
                                       const GaitTrajectoryOptions& o, GaitTrajectoryStats* stats,
                                       const SwingTerrain* terrain);

}  // namespace

std::array<Eigen::Vector3d, 4> StaticContactForces(const std::array<Eigen::Vector3d, 4>& feet,
                                                   const std::array<double, 4>& weight,
                                                   const Eigen::Vector3d& com, double weight_force) {
  std::array<Eigen::Vector3d, 4> f;
  Eigen::Matrix<double, 3, 4> A;
  Eigen::Vector4d w;
  for (int i = 0; i < 4; ++i) {
    const auto I = static_cast<std::size_t>(i);
    A.col(i) << 1.0, feet[I].x() - com.x(), feet[I].y() - com.y();
    w(i) = std::max(0.0, weight[I]);
  }
  const Eigen::Matrix3d S = A * w.asDiagonal() * A.transpose();
  const Eigen::Vector3d lambda =
      S.completeOrthogonalDecomposition().solve(Eigen::Vector3d(weight_force, 0.0, 0.0));
  Eigen::Vector4d fz = w.asDiagonal() * (A.transpose() * lambda);
  fz = fz.cwiseMax(0.0);
  const double sum = fz.sum();
  if (sum > 0.0) fz *= weight_force / sum;
  for (int i = 0; i < 4; ++i) f[static_cast<std::size_t>(i)] = Eigen::Vector3d(0, 0, fz(i));
  return f;
}

std::array<Eigen::Vector3d, 4> TorqueAwareContactForces(
    const spot_kinematics::Model& model, spot_kinematics::Data& data,
    const std::array<Eigen::Vector3d, 4>& f0, const std::array<double, 4>& weight, double gravity,
    double friction, int reweighting_iterations) {
  // Unknowns: the corrections of the loaded feet (w > 0), 3 each.
  std::array<int, 4> col{-1, -1, -1, -1};
  int n = 0;
  // Feet that carry (almost) nothing keep f0: their friction pyramid has no room.
  const double min_load = 0.02 * model.total_mass * gravity;
  for (int i = 0; i < 4; ++i) {
    if (weight[static_cast<std::size_t>(i)] > 1e-6 && f0[static_cast<std::size_t>(i)].z() > min_load) {
      col[static_cast<std::size_t>(i)] = n;
      n += 3;
    }
  }
  if (n < 6) return f0;  // fewer than two loaded feet: no internal force
  const Eigen::Vector3d& c = data.com;
  // tau(f) = tau0 - Jt df, Jt = joint columns of the foot Jacobians transposed (12 x n).
  Vector12d tau0 = model.total_mass * gravity * data.com_jacobian.row(2).tail<12>().transpose();
  Eigen::MatrixXd Jt = Eigen::MatrixXd::Zero(12, n);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, n);  // internal forces: no net force, no moment
  for (int i = 0; i < 4; ++i) {
    const auto I = static_cast<std::size_t>(i);
    tau0 -= data.foot_jacobian[I].rightCols<12>().transpose() * f0[I];
    if (col[I] < 0) continue;
    Jt.middleCols(col[I], 3) = data.foot_jacobian[I].rightCols<12>().transpose();
    const Eigen::Vector3d r = data.foot_position[I] - c;
    A.block(0, col[I], 3, 3).setIdentity();
    Eigen::Matrix3d rx;
    rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    A.block(3, col[I], 3, 3) = rx;
  }
  // Minimise sum_j w_j tau_j^2 + sum_i rho / weight_i |df_i|^2 subject to A df = 0; w_j starts
  // at 1 / effort_j^2 and is reweighted toward the largest ratios (a minimax proxy).
  Vector12d wj;
  for (int j = 0; j < 12; ++j) wj(j) = 1.0 / (model.effort_limit(j) * model.effort_limit(j));
  constexpr double kRho = 1e-6;  // (N m / effort)^2 per N^2: 100 N of internal force ~ 0.1^2
  Eigen::VectorXd df = Eigen::VectorXd::Zero(n);
  for (int it = 0; it <= reweighting_iterations; ++it) {
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 6, n + 6);
    K.topLeftCorner(n, n) = Jt.transpose() * wj.asDiagonal() * Jt;
    for (int i = 0; i < 4; ++i) {
      const auto I = static_cast<std::size_t>(i);
      if (col[I] < 0) continue;
      for (int k = 0; k < 3; ++k) K(col[I] + k, col[I] + k) += kRho / weight[I];
    }
    K.topRightCorner(n, 6) = A.transpose();
    K.bottomLeftCorner(6, n) = A;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + 6);
    rhs.head(n) = Jt.transpose() * wj.asDiagonal() * tau0;
    df = K.fullPivLu().solve(rhs).head(n);
    const Vector12d tau = tau0 - Jt * df;
    for (int j = 0; j < 12; ++j) {
      const double ratio = std::abs(tau(j)) / model.effort_limit(j);
      wj(j) = (0.05 + std::pow(ratio, 6)) / (model.effort_limit(j) * model.effort_limit(j));
    }
  }
  // Largest step along df that keeps every loaded foot in the friction pyramid (f0 is vertical).
  double alpha = 1.0;
  for (int i = 0; i < 4; ++i) {
    const auto I = static_cast<std::size_t>(i);
    if (col[I] < 0) continue;
    const Eigen::Vector3d d = df.segment<3>(col[I]);
    for (int k = 0; k < 2; ++k) {
      for (double sgn : {1.0, -1.0}) {
        // sgn (f0_k + a d_k) <= mu (f0_z + a d_z)  <=>  a (sgn d_k - mu d_z) <= mu f0_z - sgn f0_k
        const double lhs = sgn * d(k) - friction * d.z();
        const double room = friction * f0[I].z() - sgn * f0[I](k);
        if (lhs > 1e-12) alpha = std::min(alpha, std::max(0.0, room / lhs));
      }
    }
  }
  std::array<Eigen::Vector3d, 4> f = f0;
  for (int i = 0; i < 4; ++i) {
    const auto I = static_cast<std::size_t>(i);
    if (col[I] >= 0) f[I] += alpha * df.segment<3>(col[I]);
  }
  return f;
}

SupportPoseScore ScoreSupportPose(const spot_kinematics::Model& model, spot_kinematics::Data& data,
                                  const spot_kinematics::BodyPose& body,
                                  const std::array<Eigen::Vector3d, 4>& feet_liftoff,
                                  const std::array<Eigen::Vector3d, 4>& feet_touchdown, Leg swing,
                                  double gravity, double friction,
                                  std::array<Vector12d, 2>* q_out, const SwingTerrain* terrain,
                                  const spot_kinematics::BodyPose* shift_from) {
  SupportPoseScore sc;
  sc.com_margin = sc.leg_margin = std::numeric_limits<double>::infinity();
  const Eigen::Isometry3d base = body.transform();
  const Eigen::Isometry3d inv = base.inverse();
  const int L = LegIndex(swing);
  std::array<int, 3> stance{};
  for (int l = 0, n = 0; l < kNumLegs; ++l) {
    if (l != L) stance[static_cast<std::size_t>(n++)] = l;
  }
  std::array<double, 4> w{1, 1, 1, 1};
  w[static_cast<std::size_t>(L)] = 0.0;
  for (int c = 0; c < 2; ++c) {
    const auto& feet = c == 0 ? feet_liftoff : feet_touchdown;
    Vector12d q;
    for (int l = 0; l < kNumLegs; ++l) {
      const auto I = static_cast<std::size_t>(l);
      Eigen::Vector3d ql;
      const double m = spot_kinematics::LegWorkspaceMargin(
          model, spot_kinematics::kAllLegs[I], inv * spot_kinematics::FootTargetFromContact(model, feet[I]),
          spot_kinematics::KneeBranch::kBackward, &ql);
      sc.leg_margin = std::min(sc.leg_margin, m);
      q.segment<3>(3 * l) = ql;
    }
    if (q_out != nullptr) (*q_out)[static_cast<std::size_t>(c)] = q;
    spot_kinematics::ComputeKinematics(model, data, base, q);
    if (terrain != nullptr && sc.leg_margin >= 0) {
      sc.stance_clearance = std::min(sc.stance_clearance, HigherStoneLegClearance(model, data, feet, *terrain));
    }
    const Eigen::Vector3d com = data.com;
    sc.com_margin = std::min(
        sc.com_margin, spot_kinematics::TriangleMargin(
                           com.head<2>(), feet[static_cast<std::size_t>(stance[0])].head<2>(),
                           feet[static_cast<std::size_t>(stance[1])].head<2>(),
                           feet[static_cast<std::size_t>(stance[2])].head<2>()));
    if (!(sc.leg_margin > -0.5)) continue;  // far out of reach: torques meaningless
    const auto f0 = StaticContactForces(feet, w, com, model.total_mass * gravity);
    const auto f = TorqueAwareContactForces(model, data, f0, w, gravity, friction, 6);
    Vector12d tau = model.total_mass * gravity * data.com_jacobian.row(2).tail<12>().transpose();
    for (int l = 0; l < kNumLegs; ++l) {
      tau -= data.foot_jacobian[static_cast<std::size_t>(l)].rightCols<12>().transpose() *
             f[static_cast<std::size_t>(l)];
    }
    sc.torque_ratio = std::max(sc.torque_ratio, tau.cwiseAbs().cwiseQuotient(model.effort_limit).maxCoeff());
  }
  if (terrain != nullptr && shift_from != nullptr && sc.leg_margin >= 0) {
    // The body shift into this pose with the lift-off feet planted (the reference's shift
    // phase follows the straight line between the poses).
    for (double s : {0.25, 0.5, 0.75}) {
      const Eigen::Isometry3d b = LerpBody(*shift_from, body, s).transform();
      const Eigen::Isometry3d b_inv = b.inverse();
      Vector12d q;
      bool reach = true;
      for (int l = 0; l < kNumLegs && reach; ++l) {
        const auto I = static_cast<std::size_t>(l);
        const auto r = spot_kinematics::LegInverseKinematics(
            model, spot_kinematics::kAllLegs[I],
            b_inv * spot_kinematics::FootTargetFromContact(model, feet_liftoff[I]));
        reach = r.is_success();
        q.segment<3>(3 * l) = r.q;
      }
      if (!reach) continue;  // the reference clamps or interpolates such a knot (ik stats)
      spot_kinematics::ForwardKinematics(model, data, b, q);
      sc.stance_clearance =
          std::min(sc.stance_clearance, HigherStoneLegClearance(model, data, feet_liftoff, *terrain));
    }
  }
  if (!(sc.leg_margin > -0.5)) sc.torque_ratio = 10.0;
  return sc;
}

namespace {

/// Maximin of the normalised slacks of the three support requirements, with the legs' reach and
/// joint limits as a hard constraint: a pose where some leg is outside them (leg margin < 0)
/// ranks below every pose where none is, among themselves by the leg margin. (As a soft term the
/// search traded a hind leg beyond its joint limits for CoM margin: the reference then
/// interpolated that leg in joint space, its stance foot moved, 527 leg-knots on heights seed 6.)
double SupportObjective(const SupportPoseScore& s, const GaitTrajectoryOptions& o) {
  if (!(s.leg_margin >= 0)) return -1e3 + std::max(s.leg_margin, -1e2);
  // The legs' clearance from higher stones binds only below its target (1 cm short weighs as
  // much as 3 cm of CoM margin): above it a pose is not preferred for more clearance.
  const double clearance = o.support_stance_clearance > 0 && s.stance_clearance < o.support_stance_clearance
                               ? (s.stance_clearance - o.support_stance_clearance) / 0.01
                               : std::numeric_limits<double>::infinity();
  return std::min({clearance, (s.leg_margin - o.support_leg_margin) / 0.1,
                   (s.com_margin - o.support_com_margin) / 0.03,
                   (o.support_torque_ratio - s.torque_ratio) / 0.15});
}

}  // namespace

spot_kinematics::BodyPose SearchSupportPose(const spot_kinematics::Model& model,
                                            spot_kinematics::Data& data,
                                            const spot_kinematics::BodyPose& start,
                                            const std::array<Eigen::Vector3d, 4>& feet_liftoff,
                                            const std::array<Eigen::Vector3d, 4>& feet_touchdown,
                                            Leg swing, const GaitTrajectoryOptions& o,
                                            SupportPoseScore* score, const SwingTerrain* terrain,
                                            const spot_kinematics::BodyPose* shift_from) {
  const SwingTerrain* clearance_terrain = o.support_stance_clearance > 0 ? terrain : nullptr;
  auto eval = [&](const BodyPose& b) {
    return SupportObjective(ScoreSupportPose(model, data, b, feet_liftoff, feet_touchdown, swing,
                                             o.gravity, o.force_friction, nullptr,
                                             clearance_terrain, shift_from),
                            o);
  };
  BodyPose best = start;
  double best_f = eval(start);
  // Coarse grid in x-y around the gait's pose (yaw and z kept), then a compass search in x, y, yaw.
  const double r = o.support_search_radius, h = r / 6.0;
  for (int i = -6; i <= 6; ++i) {
    for (int j = -6; j <= 6; ++j) {
      BodyPose b = start;
      b.xyz.x() += i * h;
      b.xyz.y() += j * h;
      const double f = eval(b);
      if (f > best_f) {
        best_f = f;
        best = b;
      }
    }
  }
  double step = h / 2, yaw_step = 0.08;
  while (step > 0.002) {
    bool improved = false;
    for (int d = 0; d < 6; ++d) {
      BodyPose b = best;
      const double sg = d % 2 ? -1.0 : 1.0;
      if (d < 2) b.xyz.x() += sg * step;
      else if (d < 4) b.xyz.y() += sg * step;
      else b.yaw += sg * yaw_step;
      const double f = eval(b);
      if (f > best_f + 1e-9) {
        best_f = f;
        best = b;
        improved = true;
      }
    }
    if (!improved) {
      step /= 2;
      yaw_step /= 2;
    }
  }
  if (score != nullptr) {
    *score = ScoreSupportPose(model, data, best, feet_liftoff, feet_touchdown, swing, o.gravity,
                              o.force_friction, nullptr, terrain, shift_from);
  }
  return best;
}

JointTrajectory TrajectoryFromGait(const spot_kinematics::Model& model,
                                   const std::vector<spot_kinematics::Stance>& stances,
                                   const GaitTrajectoryOptions& o, GaitTrajectoryStats* stats) {
  return TrajectoryFromGaitImpl(model, stances, o, stats, nullptr);
}

JointTrajectory TrajectoryFromGait(const spot_kinematics::Model& model,
                                   const std::vector<spot_kinematics::Stance>& stances,
                                   const GaitTrajectoryOptions& o, GaitTrajectoryStats* stats,
                                   const SwingTerrain& terrain) {
  if (terrain.terrain == nullptr || terrain.shapes == nullptr) {
    throw std::invalid_argument("TrajectoryFromGait: SwingTerrain needs a terrain and leg shapes");
  }
  return TrajectoryFromGaitImpl(model, stances, o, stats, &terrain);
}

namespace {

/// TrajectoryFromGait, phase 1: the options it needs positive and the stances it can use.
/// @throws std::invalid_argument (TrajectoryFromGait's documented errors).
void CheckGaitTrajectoryInput(const std::vector<spot_kinematics::Stance>& stances,
                              const GaitTrajectoryOptions& o) {
  if (stances.empty()) throw std::invalid_argument("TrajectoryFromGait: expected >= 1 stance, got 0");
  if (!(o.shift_duration > 0) || !(o.swing_duration > 0) || !(o.final_shift_duration > 0) ||
      !(o.knot_dt > 0) || o.initial_hold < 0 || o.final_hold < 0 || o.swing_height < 0 ||
      !(o.swing_clearance >= 0) || !(o.swing_max_bulge >= 0) ||
      !(o.swing_terrain_clearance >= 0) || !(o.swing_lift_step > 0) || !(o.swing_max_lift >= 0)) {
    throw std::invalid_argument("TrajectoryFromGait: durations and knot_dt must be positive");
  }
  for (std::size_t k = 1; k < stances.size(); ++k) {
    if (!stances[k].swing || !stances[k].support) {
      throw std::invalid_argument("TrajectoryFromGait: stance " + std::to_string(k) +
                                  " has no swing leg or support phase");
    }
  }
}

/// The timed phases of a crawl reference (holds, body shifts, pre-swing holds, swings, the final
/// shift), the planned footholds and the statistics of the support-pose search and the swings.
struct PhasePlan {
  std::vector<Phase> phases;
  std::vector<PlannedFoothold> footholds;
  GaitTrajectoryStats search_stats;
  double total = 0.0;  ///< s, the end of the last phase
};

/// TrajectoryFromGait, phase 2: per stance the support pose (searched), the shift into it, the
/// hold and the swing (its bulge and lift, the clearances measured against `terrain` if given).
PhasePlan BuildPhases(const spot_kinematics::Model& model,
                      const std::vector<spot_kinematics::Stance>& stances,
                      const GaitTrajectoryOptions& o, const SwingTerrain* terrain) {
  // Body height above the feet: the pendulum length of the ZMP rule.
  auto shift_duration_for = [&](const BodyPose& a, const BodyPose& b, const Feet& feet) {
    const double dist = (b.xyz - a.xyz).head<2>().norm();
    double ground = 0.0;
    for (const auto& f : feet) ground += f.z() / kNumLegs;
    const double h = std::max(0.1, std::max(a.xyz.z(), b.xyz.z()) - ground);
    double T = o.shift_duration;
    if (o.zmp_excursion > 0) {
      T = std::max(T, std::sqrt(5.7735 * dist * h / (o.gravity * o.zmp_excursion)));
    }
    return T;
  };
  // Phases.
  PhasePlan plan;
  std::vector<Phase>& phases = plan.phases;
  double t = 0.0;
  auto add = [&](Phase p) {
    p.t0 = t;
    t += p.duration;
    phases.push_back(p);
  };
  const spot_kinematics::Stance& s0 = stances.front();
  if (o.initial_hold > 0) {
    Phase p;
    p.duration = o.initial_hold;
    p.body0 = p.body1 = s0.body;
    p.feet0 = p.feet1 = s0.feet;
    p.q0 = p.q1 = s0.q;
    add(p);
  }
  BodyPose body = s0.body;
  Vector12d q_prev = s0.q;
  spot_kinematics::Data search_data(model);
  GaitTrajectoryStats& search_stats = plan.search_stats;
  int landed = -1;
  std::vector<PlannedFoothold>& footholds = plan.footholds;
  for (std::size_t k = 1; k < stances.size(); ++k) {
    const auto& prev = stances[k - 1];
    const auto& st = stances[k];
    const auto& sp = *st.support;
    const int L = LegIndex(*st.swing);
    BodyPose support = sp.body;
    Vector12d q_lift = sp.q_liftoff, q_touch = sp.q_touchdown;
    if (o.search_support) {
      SupportPoseScore sc;
      support = SearchSupportPose(model, search_data, sp.body, prev.feet, st.feet, *st.swing, o, &sc,
                                  terrain, &body);
      search_stats.min_support_stance_clearance =
          std::min(search_stats.min_support_stance_clearance, sc.stance_clearance);
      std::array<Vector12d, 2> qs;
      (void)ScoreSupportPose(model, search_data, support, prev.feet, st.feet, *st.swing, o.gravity,
                             o.force_friction, &qs);
      if (sc.leg_margin >= 0) {
        q_lift = qs[0];
        q_touch = qs[1];
      }
      search_stats.min_support_com_margin = std::min(search_stats.min_support_com_margin, sc.com_margin);
      search_stats.min_support_leg_margin = std::min(search_stats.min_support_leg_margin, sc.leg_margin);
      search_stats.max_support_torque_ratio = std::max(search_stats.max_support_torque_ratio, sc.torque_ratio);
    }
    Phase shift;
    shift.duration = shift_duration_for(body, support, prev.feet);
    shift.body0 = body;
    shift.body1 = support;
    shift.feet0 = shift.feet1 = prev.feet;
    shift.unloading = L;
    shift.loading = landed;
    shift.q0 = q_prev;
    shift.q1 = q_lift;
    add(shift);
    if (o.pre_swing_hold > 0) {
      Phase hold = shift;
      hold.duration = o.pre_swing_hold;
      hold.body0 = support;
      hold.unloading = -1;
      hold.loading = -1;
      hold.weights_zero = L;
      hold.q0 = hold.q1 = q_lift;
      add(hold);
    }
    Phase swing;
    swing.duration = o.swing_duration;
    swing.body0 = swing.body1 = support;
    swing.feet0 = prev.feet;
    swing.feet1 = st.feet;
    swing.swing = L;
    swing.bulge = SwingBulge(prev.feet, st.feet, *st.swing, support, o.swing_clearance,
                             o.swing_max_bulge);
    if (swing.bulge.norm() > 0) {
      ++search_stats.bulged_swings;
      search_stats.max_swing_bulge = std::max(search_stats.max_swing_bulge, swing.bulge.norm());
    }
    swing.q0 = q_lift;
    swing.q1 = q_touch;
    const Eigen::Vector3d& fa = prev.feet[static_cast<std::size_t>(L)];
    const Eigen::Vector3d& fb = st.feet[static_cast<std::size_t>(L)];
    // Apex swing_height above the higher end at mid-swing (see swing_height).
    swing.lift = o.swing_height + 0.5 * std::abs(fb.z() - fa.z());
    if (terrain != nullptr) {
      const Eigen::Isometry3d sb = support.transform();
      const int knots = std::max(8, static_cast<int>(std::ceil(o.swing_duration / (2 * o.knot_dt))));
      double best = SwingClearance(model, search_data, sb, fa, fb, swing.bulge, swing.lift, L, q_lift,
                                   *terrain, knots);
      if (o.swing_terrain_clearance > 0 && best < o.swing_terrain_clearance) {
        const double base_lift = swing.lift;
        for (int j = 1; base_lift + j * o.swing_lift_step <= o.swing_max_lift + 1e-12; ++j) {
          const double lift = base_lift + j * o.swing_lift_step;
          const double c = SwingClearance(model, search_data, sb, fa, fb, swing.bulge, lift, L,
                                          q_lift, *terrain, knots);
          if (c > best + 1e-4) {
            best = c;
            swing.lift = lift;
          }
          if (c >= o.swing_terrain_clearance) break;
        }
        if (swing.lift > base_lift) ++search_stats.raised_swings;
      }
      search_stats.min_swing_clearance = std::min(search_stats.min_swing_clearance, best);
      search_stats.min_stance_leg_clearance = std::min(
          {search_stats.min_stance_leg_clearance,
           StanceLegClearance(model, search_data, sb, q_lift, L, *terrain),
           StanceLegClearance(model, search_data, sb, q_touch, L, *terrain),
           StanceLegClearance(model, search_data, st.body.transform(), st.q, -1, *terrain)});
    }
    search_stats.max_swing_lift = std::max(search_stats.max_swing_lift, swing.lift);
    add(swing);
    PlannedFoothold f;
    f.leg = *st.swing;
    f.touchdown_time = t;
    f.contact = st.feet[static_cast<std::size_t>(L)];
    f.stance_index = static_cast<int>(k);
    footholds.push_back(f);
    body = support;
    q_prev = q_touch;
    landed = L;
  }
  const auto& last = stances.back();
  if (stances.size() > 1) {
    Phase fin;
    fin.duration = std::max(o.final_shift_duration, shift_duration_for(body, last.body, last.feet));
    fin.body0 = body;
    fin.body1 = last.body;
    fin.feet0 = fin.feet1 = last.feet;
    fin.loading = landed;
    fin.q0 = q_prev;
    fin.q1 = last.q;
    add(fin);
  }
  if (o.final_hold > 0 || phases.empty()) {
    Phase p;
    p.duration = std::max(o.final_hold, o.knot_dt);
    p.body0 = p.body1 = last.body;
    p.feet0 = p.feet1 = last.feet;
    p.q0 = p.q1 = last.q;
    add(p);
  }
  plan.total = t;

  return plan;
}

/// TrajectoryFromGait, phase 3: a knot every knot_dt: the body pose and feet of its phase, the
/// legs' IK with the stance feet's rolling, contact flags and quasi-static contact forces. The IK
/// clamps and fallbacks are counted in st.
JointTrajectory SampleKnots(const spot_kinematics::Model& model, const PhasePlan& plan,
                            const GaitTrajectoryOptions& o, GaitTrajectoryStats& st) {
  const std::vector<Phase>& phases = plan.phases;
  const double total = plan.total;
  JointTrajectory traj;
  spot_kinematics::Data data(model);
  const int n = static_cast<int>(std::ceil(total / o.knot_dt - 1e-9));
  std::size_t ph = 0;
  std::array<Eigen::Vector3d, kNumLegs> roll;  // accumulated rolling of each stance foot centre
  for (auto& r : roll) r.setZero();
  std::array<Eigen::Matrix3d, kNumLegs> prev_R{}, cur_R{};
  bool have_prev_R = false;
  int swung = -1;  // the leg of the last swing phase seen
  for (int i = 0; i <= n; ++i) {
    const double tk = std::min(total, i * o.knot_dt);
    while (ph + 1 < phases.size() && tk > phases[ph].t0 + phases[ph].duration + 1e-12) ++ph;
    const Phase& p = phases[ph];
    // A swing ends on the planned foothold: the rolling it carried (faded out below) is spent.
    if (swung >= 0 && p.swing != swung) roll[static_cast<std::size_t>(swung)].setZero();
    swung = p.swing;
    const double u = std::clamp((tk - p.t0) / p.duration, 0.0, 1.0);
    const double s = MinJerk(u);
    const BodyPose bp = LerpBody(p.body0, p.body1, s);
    const Eigen::Isometry3d base = bp.transform();
    Feet contact = p.feet0;
    if (p.swing >= 0) {
      const auto L = static_cast<std::size_t>(p.swing);
      contact[L] = SwingContactPoint(p.feet0[L], p.feet1[L], p.bulge, p.lift, u);
    }
    // Stance feet roll: the sphere is rigid on the lower leg, so a change of the lower leg's
    // world orientation by a rotation vector dtheta moves its centre by r (dtheta_y, -dtheta_x)
    // (rolling without slipping on a horizontal stone). The reference follows that rolling, so
    // it does not ask the legs to slide their feet; a fixed-point iteration because the roll
    // depends on the q it produces.
    Vector12d q;
    std::array<Eigen::Vector3d, kNumLegs> centre;
    // The swing foot lifts from where its sphere rolled to and lands on the planned foothold:
    // its rolling offset fades out by (1 - s). (Dropping it at lift-off made the reference jump
    // by the whole offset, up to 0.14 rad at the knee after a long stance (measured): the foot
    // was driven into the stone at the 45 N m limits and the robot fell.)
    std::array<Eigen::Vector3d, kNumLegs> offset = roll;
    if (p.swing >= 0) offset[static_cast<std::size_t>(p.swing)] *= 1.0 - s;
    for (int l = 0; l < kNumLegs; ++l) {
      const auto L = static_cast<std::size_t>(l);
      centre[L] = spot_kinematics::FootTargetFromContact(model, contact[L]) + offset[L];
    }
    std::array<Eigen::Vector3d, kNumLegs> roll_next = roll;
    const int iterations = o.rolling_compensation ? 3 : 1;
    for (int it = 0; it < iterations; ++it) {
      for (int l = 0; l < kNumLegs; ++l) {
        const auto L = static_cast<std::size_t>(l);
        const auto leg = spot_kinematics::kAllLegs[L];
        const auto r = spot_kinematics::LegInverseKinematics(model, leg, base.inverse() * centre[L]);
        if (r.is_success()) {
          q.segment<3>(3 * l) = r.q;
        } else if (r.status == spot_kinematics::IkStatus::kJointLimit) {
          // In reach but beyond a joint limit (a hind hip_x past 45 degrees, its foot across the
          // body's midline: heights seed 6): the leg at that limit, its foot a little off the
          // target. Continuous in time, unlike the joint-space interpolation below, which jumped
          // to another configuration and moved a stance foot.
          q.segment<3>(3 * l) = r.q.cwiseMax(model.q_lower.segment<3>(3 * l))
                                    .cwiseMin(model.q_upper.segment<3>(3 * l));
          if (it + 1 == iterations) ++st.ik_clamped;
        } else {
          q.segment<3>(3 * l) = (1 - s) * p.q0.segment<3>(3 * l) + s * p.q1.segment<3>(3 * l);
          if (it + 1 == iterations) ++st.ik_fallbacks;
        }
      }
      if (!o.rolling_compensation) break;
      spot_kinematics::ForwardKinematics(model, data, base, q);
      for (int l = 0; l < kNumLegs; ++l) {
        const auto L = static_cast<std::size_t>(l);
        const int lower = model.leg(spot_kinematics::kAllLegs[L]).bodies[2];
        const Eigen::Matrix3d R = data.body_pose[static_cast<std::size_t>(lower)].linear();
        if (p.swing == l || !have_prev_R) {
          roll_next[L] = roll[L];
        } else {
          const Eigen::AngleAxisd d(R * prev_R[L].transpose());
          const Eigen::Vector3d th = d.angle() * d.axis();
          roll_next[L] = roll[L] + model.foot_radius * Eigen::Vector3d(th.y(), -th.x(), 0.0);
        }
        centre[L] = spot_kinematics::FootTargetFromContact(model, contact[L]) +
                    (p.swing == l ? offset[L] : roll_next[L]);
        if (it + 1 == iterations) cur_R[L] = R;
      }
    }
    if (o.rolling_compensation) {
      roll = roll_next;
      prev_R = cur_R;
      have_prev_R = true;
    }
    if (i > 0 && tk <= traj.t.back() + 1e-12) continue;  // duplicate end time
    traj.t.push_back(tk);
    traj.q.push_back(q);
    traj.base.push_back(base);
    std::array<bool, 4> contact_flags{true, true, true, true};
    std::array<double, 4> w{1, 1, 1, 1};
    if (p.swing >= 0) {
      contact_flags[static_cast<std::size_t>(p.swing)] = false;
      w[static_cast<std::size_t>(p.swing)] = 0.0;
    }
    if (p.unloading >= 0) w[static_cast<std::size_t>(p.unloading)] = 1.0 - s;
    if (p.weights_zero >= 0) w[static_cast<std::size_t>(p.weights_zero)] = 0.0;
    if (p.loading >= 0 && p.loading != p.unloading) w[static_cast<std::size_t>(p.loading)] = s;
    traj.in_contact.push_back(contact_flags);
    spot_kinematics::ComputeKinematics(model, data, base, q);
    const Eigen::Vector3d com = data.com;
    std::array<Eigen::Vector3d, 4> f =
        StaticContactForces(contact, w, com, model.total_mass * o.gravity);
    if (o.torque_aware_forces) {
      f = TorqueAwareContactForces(model, data, f, w, o.gravity, o.force_friction, 6);
    }
    traj.contact_force.push_back(f);
  }
  return traj;
}

/// TrajectoryFromGait, phase 4: joint velocities (central differences), the footholds, the final
/// feet, and the statistics of the phases into st.
void FinishTrajectory(const spot_kinematics::Stance& last, const PhasePlan& plan,
                      JointTrajectory& traj, GaitTrajectoryStats& st) {
  // Velocities: central differences (one-sided at the ends).
  const std::size_t K = traj.t.size();
  traj.v.assign(K, Vector12d::Zero());
  for (std::size_t i = 0; i < K && K > 1; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == K ? K - 1 : i + 1;
    traj.v[i] = (traj.q[b] - traj.q[a]) / (traj.t[b] - traj.t[a]);
  }
  traj.footholds = plan.footholds;
  traj.final_feet = last.feet;
  st.knots = static_cast<int>(K);
  st.min_support_com_margin = plan.search_stats.min_support_com_margin;
  st.min_support_leg_margin = plan.search_stats.min_support_leg_margin;
  st.max_support_torque_ratio = plan.search_stats.max_support_torque_ratio;
  st.bulged_swings = plan.search_stats.bulged_swings;
  st.max_swing_bulge = plan.search_stats.max_swing_bulge;
  st.raised_swings = plan.search_stats.raised_swings;
  st.max_swing_lift = plan.search_stats.max_swing_lift;
  st.min_swing_clearance = plan.search_stats.min_swing_clearance;
  st.min_stance_leg_clearance = plan.search_stats.min_stance_leg_clearance;
  st.min_support_stance_clearance = plan.search_stats.min_support_stance_clearance;
}

JointTrajectory TrajectoryFromGaitImpl(const spot_kinematics::Model& model,
                                       const std::vector<spot_kinematics::Stance>& stances,
                                       const GaitTrajectoryOptions& o, GaitTrajectoryStats* stats,
                                       const SwingTerrain* terrain) {
  CheckGaitTrajectoryInput(stances, o);
  const PhasePlan plan = BuildPhases(model, stances, o, terrain);
  GaitTrajectoryStats st;
  JointTrajectory traj = SampleKnots(model, plan, o, st);
  FinishTrajectory(stances.back(), plan, traj, st);
  if (stats != nullptr) *stats = st;
  traj.validate();
  return traj;
}

}  // namespace

}  // namespace spot_control

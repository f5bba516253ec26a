#pragma once
/// @file
/// Templated copy of Spot's kinematic chain (FK, foot sphere centres, CoM, angular momentum about
/// the CoM) for automatic differentiation. Every number comes from a loaded
/// spot_kinematics::Model; the test `CentroidalChain.MatchesSpotKinematics` checks agreement
/// with spot_kinematics' ForwardKinematics / CenterOfMass / ComputeCentroidalMomentum to 1e-12.
///
/// Base: position p (world), orientation R = R_h Exp(phi) (see rotation.h). Velocity v (18) uses
/// spot_kinematics' convention: [base-origin linear velocity (world), base angular velocity
/// (world), joint rates].

#include <array>
#include <vector>

#include <Eigen/Core>

#include "spot_kinematics/model.h"
#include "spot_wbc/rotation.h"

namespace spot_wbc {

struct ChainBody {
  int parent = -1;
  Eigen::Matrix3d placement_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d placement_translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  int q_index = -1;
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  bool identity_placement = true;  ///< placement_rotation == I (the Model's invariant)
  Eigen::Matrix3d axis_k = Eigen::Matrix3d::Zero();   ///< [axis]x
  Eigen::Matrix3d axis_k2 = Eigen::Matrix3d::Zero();  ///< [axis]x^2
};

/// R c for a constant vector c, with scalar T * double products only (works for nested AD).
template <class T>
Vec3<T> MulConst(const Mat3<T>& r, const Eigen::Vector3d& c) {
  Vec3<T> out;
  for (int i = 0; i < 3; ++i) out(i) = r(i, 0) * c(0) + r(i, 1) * c(1) + r(i, 2) * c(2);
  return out;
}
/// A v for a constant matrix A.
template <class T>
Vec3<T> ConstMul(const Eigen::Matrix3d& a, const Vec3<T>& v) {
  Vec3<T> out;
  for (int i = 0; i < 3; ++i) out(i) = v(0) * a(i, 0) + v(1) * a(i, 1) + v(2) * a(i, 2);
  return out;
}
/// Rotation of a chain body's joint: I + sin(q) K + (1 - cos q) K^2 with constant K, K^2.
template <class T>
Mat3<T> JointRotation(const ChainBody& b, const T& q) {
  using std::cos;
  using std::sin;
  const T s = sin(q);
  const T c1 = constant<T>(1.0) - cos(q);
  Mat3<T> r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r(i, j) = s * b.axis_k(i, j) + c1 * b.axis_k2(i, j);
      if (i == j) r(i, j) += constant<T>(1.0);
    }
  }
  return r;
}
/// Parent rotation times a body's joint frame and joint rotation.
template <class T>
Mat3<T> ChildRotation(const Mat3<T>& parent, const ChainBody& b, const T& q) {
  if (b.identity_placement) return parent * JointRotation(b, q);
  Mat3<T> pr;
  for (int i = 0; i < 3; ++i) pr.row(i) = ConstMul<T>(b.placement_rotation.transpose(), Vec3<T>(parent.row(i).transpose())).transpose();
  return pr * JointRotation(b, q);
}

/// The chain's constants, read from the Model.
struct CentroidalChain {
  static constexpr std::size_t kMaxBodies = 16;
  /// @throws std::invalid_argument if a body's parent does not precede it or there are more
  /// than kMaxBodies bodies.
  explicit CentroidalChain(const spot_kinematics::Model& model);

  std::vector<ChainBody> bodies;  ///< bodies[0] is the base; parents precede children
  std::array<std::array<int, 3>, spot_kinematics::kNumLegs> leg_bodies{};  ///< hip, upper, lower
  std::array<Eigen::Vector3d, spot_kinematics::kNumLegs> foot_offset;  ///< in the lower leg
  double total_mass = 0.0;
  double foot_radius = 0.0;

  /// Foot sphere centre in world. @param q_leg (hip_x, hip_y, knee) of that leg.
  template <class T>
  Vec3<T> FootPosition(int leg, const Eigen::Matrix3d& heading, const T* p, const T* phi,
                       const T* q_leg) const;
  /// Whole-body CoM in world. @param q 12 joint angles.
  template <class T>
  Vec3<T> CenterOfMass(const Eigen::Matrix3d& heading, const T* p, const T* phi, const T* q) const;
  /// Angular momentum about the CoM in world (independent of the base position).
  template <class T>
  Vec3<T> AngularMomentum(const Eigen::Matrix3d& heading, const T* phi, const T* q,
                          const T* v) const;

  /// Per-leg terms of the CoM and of the angular momentum about it, for Hessians by small
  /// per-leg AutoDiff. Group l = the leg's three bodies (group 0 also holds the base body),
  /// evaluated with the base at the origin (p = 0) and zero base linear velocity:
  ///   S_l = sum_i m_i c_i,   P_l = sum_i m_i cdot_i,
  ///   K_l = sum_i (R_i I_i R_i^T w_i + m_i c_i x cdot_i)          (i in group l).
  /// Then (M = total mass, S = sum_l S_l, P = sum_l P_l):
  ///   CoM = p + S / M,    h_G = sum_l K_l - S x P / M
  /// (the base linear velocity cancels in h_G). S_l depends on (phi, q_l) only; P_l, K_l on
  /// (phi, q_l, omega, qdot_l) and linearly on (omega, qdot_l).
  /// @param q_leg, qd_leg that leg's 3 joint angles and rates; @param w base angular velocity
  /// (world).
  template <class T>
  Vec3<T> LegMassMoment(int leg, const Eigen::Matrix3d& heading, const T* phi,
                        const T* q_leg) const;
  template <class T>
  void LegMomentum(int leg, const Eigen::Matrix3d& heading, const T* phi, const T* q_leg,
                   const T* w, const T* qd_leg, Vec3<T>& s, Vec3<T>& p, Vec3<T>& k) const;
};

// ---------------------------------------------------------------------------------------------

template <class T>
Vec3<T> CentroidalChain::FootPosition(int leg, const Eigen::Matrix3d& heading, const T* p,
                                      const T* phi, const T* q_leg) const {
  Mat3<T> r = heading.template cast<T>() * RotationExp(Vec3<T>(phi[0], phi[1], phi[2]));
  Vec3<T> pos(p[0], p[1], p[2]);
  for (int k = 0; k < 3; ++k) {
    const ChainBody& b = bodies[static_cast<std::size_t>(leg_bodies[static_cast<std::size_t>(leg)][static_cast<std::size_t>(k)])];
    pos += MulConst<T>(r, b.placement_translation);
    r = ChildRotation(r, b, q_leg[k]);
  }
  return pos + MulConst<T>(r, foot_offset[static_cast<std::size_t>(leg)]);
}

template <class T>
Vec3<T> CentroidalChain::CenterOfMass(const Eigen::Matrix3d& heading, const T* p, const T* phi,
                                      const T* q) const {
  const std::size_t n = bodies.size();
  std::array<Mat3<T>, kMaxBodies> r;
  std::array<Vec3<T>, kMaxBodies> pos;
  r[0] = heading.template cast<T>() * RotationExp(Vec3<T>(phi[0], phi[1], phi[2]));
  pos[0] = Vec3<T>(p[0], p[1], p[2]);
  Vec3<T> sum = (MulConst<T>(r[0], bodies[0].com) + pos[0]) * constant<T>(bodies[0].mass);
  for (std::size_t i = 1; i < n; ++i) {
    const ChainBody& b = bodies[i];
    const auto pi = static_cast<std::size_t>(b.parent);
    pos[i] = pos[pi] + MulConst<T>(r[pi], b.placement_translation);
    r[i] = ChildRotation(r[pi], b, q[b.q_index]);
    sum += (pos[i] + MulConst<T>(r[i], b.com)) * constant<T>(b.mass);
  }
  return sum / constant<T>(total_mass);
}

template <class T>
Vec3<T> CentroidalChain::AngularMomentum(const Eigen::Matrix3d& heading, const T* phi,
                                         const T* q, const T* v) const {
  const std::size_t n = bodies.size();
  std::array<Mat3<T>, kMaxBodies> r;
  std::array<Vec3<T>, kMaxBodies> pos, w, vel, c, cdot;
  r[0] = heading.template cast<T>() * RotationExp(Vec3<T>(phi[0], phi[1], phi[2]));
  pos[0].setConstant(constant<T>(0.0));
  vel[0] = Vec3<T>(v[0], v[1], v[2]);
  w[0] = Vec3<T>(v[3], v[4], v[5]);
  Vec3<T> csum = Vec3<T>::Constant(constant<T>(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    const ChainBody& b = bodies[i];
    if (i > 0) {
      const auto pi = static_cast<std::size_t>(b.parent);
      pos[i] = pos[pi] + MulConst<T>(r[pi], b.placement_translation);
      r[i] = ChildRotation(r[pi], b, q[b.q_index]);
      vel[i] = vel[pi] + w[pi].cross(pos[i] - pos[pi]);
      // The joint axis is invariant under its own rotation: R_i axis = joint frame axis.
      w[i] = w[pi] + MulConst<T>(r[i], b.axis) * v[6 + b.q_index];
    }
    const Vec3<T> rc = MulConst<T>(r[i], b.com);
    c[i] = pos[i] + rc;
    cdot[i] = vel[i] + w[i].cross(rc);
    csum += c[i] * constant<T>(b.mass);
  }
  const Vec3<T> com = csum / constant<T>(total_mass);
  Vec3<T> h = Vec3<T>::Constant(constant<T>(0.0));
  for (std::size_t i = 0; i < n; ++i) {
    const ChainBody& b = bodies[i];
    h += r[i] * ConstMul<T>(b.inertia, Vec3<T>(r[i].transpose() * w[i]));
    h += (c[i] - com).cross(cdot[i]) * constant<T>(b.mass);
  }
  return h;
}

template <class T>
Vec3<T> CentroidalChain::LegMassMoment(int leg, const Eigen::Matrix3d& heading, const T* phi,
                                       const T* q_leg) const {
  Mat3<T> r = heading.template cast<T>() * RotationExp(Vec3<T>(phi[0], phi[1], phi[2]));
  Vec3<T> sum = Vec3<T>::Constant(constant<T>(0.0));
  if (leg == 0) sum = MulConst<T>(r, bodies[0].com) * constant<T>(bodies[0].mass);
  Vec3<T> pos = Vec3<T>::Constant(constant<T>(0.0));
  for (int k = 0; k < 3; ++k) {
    const ChainBody& b = bodies[static_cast<std::size_t>(leg_bodies[static_cast<std::size_t>(leg)][static_cast<std::size_t>(k)])];
    pos += MulConst<T>(r, b.placement_translation);
    r = ChildRotation(r, b, q_leg[k]);
    sum += (pos + MulConst<T>(r, b.com)) * constant<T>(b.mass);
  }
  return sum;
}

template <class T>
void CentroidalChain::LegMomentum(int leg, const Eigen::Matrix3d& heading, const T* phi,
                                  const T* q_leg, const T* w_base, const T* qd_leg, Vec3<T>& s,
                                  Vec3<T>& p, Vec3<T>& k) const {
  Mat3<T> r = heading.template cast<T>() * RotationExp(Vec3<T>(phi[0], phi[1], phi[2]));
  Vec3<T> pos = Vec3<T>::Constant(constant<T>(0.0));
  Vec3<T> vel = Vec3<T>::Constant(constant<T>(0.0));
  Vec3<T> w(w_base[0], w_base[1], w_base[2]);
  s = p = k = Vec3<T>::Constant(constant<T>(0.0));
  auto add = [&](const ChainBody& b) {
    const Vec3<T> rc = MulConst<T>(r, b.com);
    const Vec3<T> c = pos + rc;
    const Vec3<T> cdot = vel + w.cross(rc);
    const T m = constant<T>(b.mass);
    s += c * m;
    p += cdot * m;
    k += r * ConstMul<T>(b.inertia, Vec3<T>(r.transpose() * w));
    k += c.cross(cdot) * m;
  };
  if (leg == 0) add(bodies[0]);
  for (int j = 0; j < 3; ++j) {
    const ChainBody& b = bodies[static_cast<std::size_t>(leg_bodies[static_cast<std::size_t>(leg)][static_cast<std::size_t>(j)])];
    const Vec3<T> dpos = MulConst<T>(r, b.placement_translation);
    vel += w.cross(dpos);
    pos += dpos;
    r = ChildRotation(r, b, q_leg[j]);
    w += MulConst<T>(r, b.axis) * qd_leg[j];
    add(b);
  }
}

}  // namespace spot_wbc

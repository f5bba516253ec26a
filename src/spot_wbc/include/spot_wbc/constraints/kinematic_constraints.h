#pragma once
/// @file
/// Constraint sets tied to the robot's kinematics: velocity consistency (constraint 5, on the
/// manifold for the orientation), body orientation (4), CoM and centroidal momentum as
/// functions of (q, v) (8), stance feet fixed on their footholds (12) and swing-foot clearance
/// (13). Each is a group of small elements differentiated exactly by AutoDiff.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "spot_wbc/centroidal_chain.h"
#include "spot_wbc/nlp/element_constraint_set.h"
#include "spot_wbc/step_layout.h"

namespace spot_wbc {

/// Group "velocity", per interval n = 0..N-2:
///   p_{n+1} - p_n - h_n v_lin,n = 0;  joints_{n+1} - joints_n - h_n qdot_n = 0;
///   sinevec(Exp(phi_{n+1}) Exp(phi_n)^T Exp(h_n R_h^T omega_n)^T) = 0, i.e.
///   R_{n+1} = exp(h_n [omega_n]x) R_n (spot_kinematics::IntegrateBase's convention).
class VelocityConstraint final : public nlp::ElementConstraintSet<VelocityConstraint> {
 public:
  static constexpr int kJacobianVars = 10;
  static constexpr int kHessianVars = 10;
  static constexpr int kHessianNonlinear = 10;
  VelocityConstraint(const StepLayout& layout, const Eigen::Matrix3d& heading);
  ~VelocityConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  Eigen::Matrix3d heading_;
};

/// Group "orientation": |phi_n|^2 <= bound^2 at the given knots (angle to the heading frame).
class OrientationConstraint final : public nlp::ElementConstraintSet<OrientationConstraint> {
 public:
  static constexpr int kHessianVars = 3;
  static constexpr int kHessianNonlinear = 3;
  OrientationConstraint(const StepLayout& layout, const std::vector<int>& knots, double bound);
  ~OrientationConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;
};

/// Group "com_kinematics": r_n - CoM(q_n) = 0 at every knot.
class ComKinematicsConstraint final : public nlp::ElementConstraintSet<ComKinematicsConstraint> {
 public:
  static constexpr int kJacobianVars = 21;
  /// Hessian by per-leg AutoDiff (CentroidalChain::LegMassMoment, 6 nonlinear of 6 variables
  /// per leg) instead of nested AutoDiff over the whole element.
  static constexpr bool kCustomHessian = true;
  void CustomElementHessian(const nlp::Element& e, const double* x, const double* lambda,
                            HessianColumns& columns) const;
  /// @param q_fixed per knot: q is fixed there (its Hessian entries are then not needed).
  ComKinematicsConstraint(const StepLayout& layout, const CentroidalChain& chain,
                          const Eigen::Matrix3d& heading, const std::vector<bool>& q_fixed);
  ~ComKinematicsConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  const CentroidalChain& chain_;
  Eigen::Matrix3d heading_;
};

/// Group "centroidal_momentum": H_n - h_G,angular(q_n, v_n) / m = 0 at every knot (H is
/// stored scaled by 1/m).
class CentroidalMomentumConstraint final
    : public nlp::ElementConstraintSet<CentroidalMomentumConstraint> {
 public:
  static constexpr int kJacobianVars = 36;
  /// Hessian by per-leg AutoDiff (CentroidalChain::LegMomentum, 6 nonlinear of 12 variables
  /// per leg) instead of nested AutoDiff over the whole element.
  static constexpr bool kCustomHessian = true;
  void CustomElementHessian(const nlp::Element& e, const double* x, const double* lambda,
                            HessianColumns& columns) const;
  // The coupling S x P / M between the legs is added through its exact chain rule:
  // S^T B P with B = -[lambda]x gives J_S^T B J_P + J_P^T B^T J_S plus the legs' terms.
  CentroidalMomentumConstraint(const StepLayout& layout, const CentroidalChain& chain,
                               const Eigen::Matrix3d& heading, const std::vector<bool>& q_fixed);
  ~CentroidalMomentumConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  const CentroidalChain& chain_;
  Eigen::Matrix3d heading_;
};

/// One foot at one knot: the sphere centre target (stance) or the minimum sole height (swing).
struct FootTarget {
  int knot = 0;
  int leg = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< stance: sphere centre in world
  double min_sole_z = 0.0;                              ///< swing: lowest allowed sole z
};

/// Group "stance_feet": foot sphere centre(q_n) - target = 0 (target = foothold + r e_z).
class StanceFootConstraint final : public nlp::ElementConstraintSet<StanceFootConstraint> {
 public:
  static constexpr int kJacobianVars = 9;
  static constexpr int kHessianVars = 9;
  static constexpr int kHessianNonlinear = 6;
  StanceFootConstraint(const StepLayout& layout, const CentroidalChain& chain,
                       const Eigen::Matrix3d& heading, const std::vector<FootTarget>& targets);
  ~StanceFootConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  const CentroidalChain& chain_;
  Eigen::Matrix3d heading_;
  std::vector<FootTarget> targets_;
};

/// Group "swing_clearance": sole z (sphere centre z - radius) >= min_sole_z.
class SwingClearanceConstraint final : public nlp::ElementConstraintSet<SwingClearanceConstraint> {
 public:
  static constexpr int kJacobianVars = 9;
  static constexpr int kHessianVars = 9;
  static constexpr int kHessianNonlinear = 6;
  SwingClearanceConstraint(const StepLayout& layout, const CentroidalChain& chain,
                           const Eigen::Matrix3d& heading, const std::vector<FootTarget>& targets);
  ~SwingClearanceConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  const CentroidalChain& chain_;
  Eigen::Matrix3d heading_;
};


/// One stance leg at one knot whose static joint torques are bounded (JointTorqueConstraint).
struct TorqueTarget {
  int knot = 0;
  int leg = 0;
  bool q_fixed = false;  ///< the knot's configuration is fixed (the element is then linear in f)
};

/// Group "joint_torque" (beyond the paper; WbcOptions::torque_limit_ratio): the static joint
/// torques of a stance leg, the joint rows of spot_sim's feed-forward
///   S tau = -J_com^T (m g_vec) - sum_i J_i^T f_i   (g_vec = -g e_z),
/// restricted to that leg: for its joint j (axis a_j and origin o_j in world),
///   tau_j = a_j . ( sum_{bodies i below j} (c_i - o_j) x (m_i g e_z) - (p_foot - o_j) x F ),
/// F = m g f the force on the foot (sphere centre, as spot_kinematics' foot Jacobian).
/// Rows: tau_j / effort_j in [-ratio, ratio], j = hip_x, hip_y, knee. Element variables
/// [phi (3), the leg's joints (3), its force (3)]: independent of the base position; affine in f
/// once (phi, q) are fixed.
class JointTorqueConstraint final : public nlp::ElementConstraintSet<JointTorqueConstraint> {
 public:
  static constexpr int kJacobianVars = 9;
  static constexpr int kHessianVars = 9;
  static constexpr int kHessianNonlinear = 6;
  /// @param effort the 12 joint effort limits (N m, spot_kinematics order); @param ratio > 0.
  JointTorqueConstraint(const StepLayout& layout, const CentroidalChain& chain,
                        const Eigen::Matrix3d& heading, const std::vector<TorqueTarget>& targets,
                        const Eigen::Matrix<double, 12, 1>& effort, double ratio, double gravity);
  ~JointTorqueConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  const CentroidalChain& chain_;
  Eigen::Matrix3d heading_;
  Eigen::Matrix<double, 12, 1> inv_effort_;
  double gravity_;
};

// ---------------------------------------------------------------------------------------------

template <class T>
void VelocityConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  if (e.kind == 0) {  // position: [p_n, p_{n+1}, v_lin, h]
    for (int c = 0; c < 3; ++c) g[c] = x[3 + c] - x[c] - x[9] * x[6 + c];
  } else if (e.kind == 1) {  // joint: [q_n, q_{n+1}, qdot, h]
    g[0] = x[1] - x[0] - x[3] * x[2];
  } else {  // orientation: [phi_n, phi_{n+1}, omega (world), h]
    const Vec3<T> w(x[6], x[7], x[8]);
    const Vec3<T> wh = heading_.transpose().template cast<T>() * w * x[9];
    const Mat3<T> err = RotationExp(Vec3<T>(x[3], x[4], x[5])) *
                        RotationExp(Vec3<T>(x[0], x[1], x[2])).transpose() *
                        RotationExp(wh).transpose();
    const Vec3<T> s = RotationSineVector<T>(err);
    for (int c = 0; c < 3; ++c) g[c] = s(c);
  }
}

template <class T>
void OrientationConstraint::EvalElement(const nlp::Element&, const T* x, T* g) const {
  g[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
}

template <class T>
void ComKinematicsConstraint::EvalElement(const nlp::Element&, const T* x, T* g) const {
  // [p (3), phi (3), joints (12), r (3)]
  const Vec3<T> c = chain_.CenterOfMass<T>(heading_, x, x + 3, x + 6);
  for (int k = 0; k < 3; ++k) g[k] = x[18 + k] - c(k);
}

template <class T>
void CentroidalMomentumConstraint::EvalElement(const nlp::Element&, const T* x, T* g) const {
  // [phi (3), joints (12), v (18), H (3)]
  const Vec3<T> h = chain_.AngularMomentum<T>(heading_, x, x + 3, x + 15);
  for (int k = 0; k < 3; ++k) g[k] = x[33 + k] - h(k) / chain_.total_mass;
}

template <class T>
void StanceFootConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  // [p (3), phi (3), leg joints (3)]
  const Vec3<T> pf = chain_.FootPosition<T>(e.leg, heading_, x, x + 3, x + 6);
  const Eigen::Vector3d& t = targets_[static_cast<std::size_t>(e.kind)].position;
  for (int k = 0; k < 3; ++k) g[k] = pf(k) - t(k);
}

template <class T>
void SwingClearanceConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  const Vec3<T> pf = chain_.FootPosition<T>(e.leg, heading_, x, x + 3, x + 6);
  g[0] = pf(2) - chain_.foot_radius;
}


template <class T>
void JointTorqueConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  // [phi (3), leg joints (3), f (3, scaled by 1 / (m g))]; the base position cancels.
  const auto leg = static_cast<std::size_t>(e.leg);
  Mat3<T> r = heading_.template cast<T>() * RotationExp(Vec3<T>(x[0], x[1], x[2]));
  Vec3<T> pos = Vec3<T>::Constant(constant<T>(0.0));
  std::array<Vec3<T>, 3> o, a, c;
  for (int k = 0; k < 3; ++k) {
    const ChainBody& b = chain_.bodies[static_cast<std::size_t>(chain_.leg_bodies[leg][static_cast<std::size_t>(k)])];
    pos += MulConst<T>(r, b.placement_translation);
    r = ChildRotation(r, b, x[3 + k]);
    o[static_cast<std::size_t>(k)] = pos;
    a[static_cast<std::size_t>(k)] = MulConst<T>(r, b.axis);
    c[static_cast<std::size_t>(k)] = pos + MulConst<T>(r, b.com);
  }
  const Vec3<T> foot = pos + MulConst<T>(r, chain_.foot_offset[leg]);
  const double mg = chain_.total_mass * gravity_;
  const Vec3<T> force(x[6] * mg, x[7] * mg, x[8] * mg);
  for (int j = 0; j < 3; ++j) {
    const auto J = static_cast<std::size_t>(j);
    Vec3<T> moment = -(foot - o[J]).cross(force);
    for (int i = j; i < 3; ++i) {
      const ChainBody& b = chain_.bodies[static_cast<std::size_t>(chain_.leg_bodies[leg][static_cast<std::size_t>(i)])];
      const Vec3<T> d = c[static_cast<std::size_t>(i)] - o[J];
      const double w = b.mass * gravity_;
      // d x (w e_z) = w (d_y, -d_x, 0)
      moment(0) += d(1) * w;
      moment(1) -= d(0) * w;
    }
    g[j] = (a[J](0) * moment(0) + a[J](1) * moment(1) + a[J](2) * moment(2)) * inv_effort_(3 * e.leg + j);
  }
}

}  // namespace spot_wbc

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
///   R_{n+1} = exp(h_n [omega_n]x) R_n (spot_kinematics::integrateBase's convention).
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
  /// Hessian by per-leg AutoDiff (CentroidalChain::legMassMoment, 6 nonlinear of 6 variables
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
  /// Hessian by per-leg AutoDiff (CentroidalChain::legMomentum, 6 nonlinear of 12 variables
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
    const Mat3<T> err = rotationExp(Vec3<T>(x[3], x[4], x[5])) *
                        rotationExp(Vec3<T>(x[0], x[1], x[2])).transpose() *
                        rotationExp(wh).transpose();
    const Vec3<T> s = rotationSineVector<T>(err);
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
  const Vec3<T> c = chain_.centerOfMass<T>(heading_, x, x + 3, x + 6);
  for (int k = 0; k < 3; ++k) g[k] = x[18 + k] - c(k);
}

template <class T>
void CentroidalMomentumConstraint::EvalElement(const nlp::Element&, const T* x, T* g) const {
  // [phi (3), joints (12), v (18), H (3)]
  const Vec3<T> h = chain_.angularMomentum<T>(heading_, x, x + 3, x + 15);
  for (int k = 0; k < 3; ++k) g[k] = x[33 + k] - h(k) / chain_.total_mass;
}

template <class T>
void StanceFootConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  // [p (3), phi (3), leg joints (3)]
  const Vec3<T> pf = chain_.footPosition<T>(e.leg, heading_, x, x + 3, x + 6);
  const Eigen::Vector3d& t = targets_[static_cast<std::size_t>(e.kind)].position;
  for (int k = 0; k < 3; ++k) g[k] = pf(k) - t(k);
}

template <class T>
void SwingClearanceConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  const Vec3<T> pf = chain_.footPosition<T>(e.leg, heading_, x, x + 3, x + 6);
  g[0] = pf(2) - chain_.foot_radius;
}

}  // namespace spot_wbc

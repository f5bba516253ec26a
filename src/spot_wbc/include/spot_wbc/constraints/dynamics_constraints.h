#pragma once
/// @file
/// Centroidal dynamics (constraints 10, 11): Newton's law and the moment of the contact forces,
/// integrated exactly for contact forces linear in time over each interval (the dense
/// reference interpolates them so): the CoM is then a cubic per interval whose acceleration is
/// sum f / m + g at every instant, not only at the knots. The angular momentum is integrated
/// by the trapezoidal rule.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "spot_wbc/constraints/contact_constraints.h"
#include "spot_wbc/rotation.h"
#include "spot_wbc/nlp/element_constraint_set.h"
#include "spot_wbc/step_layout.h"

namespace spot_wbc {

/// Group "com_dynamics" (n = 0..N-2 for the first two, 0..N-1 for the third):
///   r_{n+1} - r_n - h_n rd_n - h_n^2 (2 rdd_n + rdd_{n+1}) / 6 = 0
///   rd_{n+1} - rd_n - h_n (rdd_n + rdd_{n+1}) / 2 = 0
///   rdd_n - g sum_i fhat_n^i - (0, 0, -g) = 0                          (loaded feet)
/// (fhat = f / (m g), so sum f / m = g sum fhat). With rdd linear in t between the knots (the
/// forces linear in t), the first two are the exact integrals: r(t) = r_n + rd_n s +
/// rdd_n s^2 / 2 + (rdd_{n+1} - rdd_n) s^3 / (6 h_n), s = t - t_n, passes through r_{n+1} with
/// slope rd_{n+1} (ComCubic evaluates it). Forward Euler (r_{n+1} = r_n + h_n rd_n, ...) made
/// each knot's force act one interval late and kept the CoM still over the first interval.
class ComDynamicsConstraint final : public nlp::ElementConstraintSet<ComDynamicsConstraint> {
 public:
  static constexpr int kHessianVars = 16;
  static constexpr int kHessianNonlinear = 1;
  ComDynamicsConstraint(const StepLayout& layout, const ContactSchedule& contact);
  ~ComDynamicsConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;
};

/// Group "angular_momentum_dynamics" (H stored as H / m):
///   H_{n+1} - H_n - h_n (Hd_n + Hd_{n+1}) / 2 = 0                 (n = 0..N-2, trapezoidal)
///   Hd_n - g sum_i (c_n^i - r_n) x fhat_n^i = 0                   (n = 0..N-1, loaded feet)
/// c_n^i is the contact point of foot i (its foothold: stance feet are fixed there).
class AngularMomentumDynamicsConstraint final
    : public nlp::ElementConstraintSet<AngularMomentumDynamicsConstraint> {
 public:
  static constexpr int kHessianVars = 18;
  static constexpr int kHessianNonlinear = 3;
  AngularMomentumDynamicsConstraint(const StepLayout& layout, const ContactSchedule& contact,
                                    const std::vector<std::array<Eigen::Vector3d, 4>>& points);
  ~AngularMomentumDynamicsConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  ContactSchedule contact_;
  std::vector<std::array<Eigen::Vector3d, 4>> points_;
};

// ---------------------------------------------------------------------------------------------

template <class T>
void ComDynamicsConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  if (e.kind == 0) {  // [r_n, r_{n+1}, rd_n, rdd_n, rdd_{n+1} (3 each), h]
    const T h = x[15];
    for (int c = 0; c < 3; ++c) {
      g[c] = x[3 + c] - x[c] - h * x[6 + c] - h * h * (2.0 * x[9 + c] + x[12 + c]) / 6.0;
    }
  } else if (e.kind == 2) {  // [rd_n, rd_{n+1}, rdd_n, rdd_{n+1} (3 each), h]
    for (int c = 0; c < 3; ++c) g[c] = x[3 + c] - x[c] - 0.5 * x[12] * (x[6 + c] + x[9 + c]);
  } else {  // [rdd (3), fhat of k contacts (3k)]
    const int k = (static_cast<int>(e.vars.size()) - 3) / 3;
    for (int c = 0; c < 3; ++c) {
      T s = x[c];
      for (int i = 0; i < k; ++i) s -= x[3 + 3 * i + c] * kGravity;
      g[c] = s;
    }
    g[2] += kGravity;
  }
}

template <class T>
void AngularMomentumDynamicsConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  if (e.kind == 0) {  // [H_n, H_{n+1}, Hd_n, Hd_{n+1} (3 each), h]
    for (int c = 0; c < 3; ++c) g[c] = x[3 + c] - x[c] - 0.5 * x[12] * (x[6 + c] + x[9 + c]);
  } else {  // [Hd (3), r (3), fhat of the contacts in leg order (3k)]
    const Vec3<T> r(x[3], x[4], x[5]);
    Vec3<T> m(x[0], x[1], x[2]);
    int j = 0;
    for (int leg = 0; leg < 4; ++leg) {
      if (!contact_[static_cast<std::size_t>(e.knot)][static_cast<std::size_t>(leg)]) continue;
      const Vec3<T> arm = points_[static_cast<std::size_t>(e.knot)][static_cast<std::size_t>(leg)].template cast<T>() - r;
      const Vec3<T> f(x[6 + 3 * j], x[7 + 3 * j], x[8 + 3 * j]);
      m -= arm.cross(f) * constant<T>(kGravity);
      ++j;
    }
    for (int c = 0; c < 3; ++c) g[c] = m(c);
  }
}

}  // namespace spot_wbc

#pragma once
/// @file
/// Centroidal dynamics (constraints 10, 11): forward Euler on the CoM and on the angular momentum
/// about it, Newton's law and the moment of the contact forces.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "spot_wbc/constraints/contact_constraints.h"
#include "spot_wbc/rotation.h"
#include "spot_wbc/nlp/element_constraint_set.h"
#include "spot_wbc/step_layout.h"

namespace spot_wbc {

/// Group "com_dynamics":
///   r_{n+1} - r_n - h_n rd_n = 0, rd_{n+1} - rd_n - h_n rdd_n = 0     (n = 0..N-2)
///   rdd_n - g sum_i fhat_n^i - (0, 0, -g) = 0                          (n = 0..N-1, contacts)
/// (fhat = f / (m g), so sum f / m = g sum fhat).
class ComDynamicsConstraint final : public nlp::ElementConstraintSet<ComDynamicsConstraint> {
 public:
  static constexpr int kHessianVars = 10;
  static constexpr int kHessianNonlinear = 1;
  ComDynamicsConstraint(const StepLayout& layout, const ContactSchedule& contact);
  ~ComDynamicsConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;
};

/// Group "angular_momentum_dynamics" (H stored as H / m):
///   H_{n+1} - H_n - h_n Hd_n = 0                                  (n = 0..N-2)
///   Hd_n - g sum_i (c_n^i - r_n) x fhat_n^i = 0                   (n = 0..N-1)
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
  if (e.kind == 0) {  // [a_n (3), a_{n+1} (3), b_n (3), h]: a_{n+1} - a_n - h b_n
    for (int c = 0; c < 3; ++c) g[c] = x[3 + c] - x[c] - x[9] * x[6 + c];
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
  if (e.kind == 0) {
    for (int c = 0; c < 3; ++c) g[c] = x[3 + c] - x[c] - x[9] * x[6 + c];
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

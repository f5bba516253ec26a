#pragma once
/// @file
/// Forward-mode automatic differentiation types (Eigen's unsupported AutoDiff module).
///
/// Ad1 carries a gradient with at most kMaxElementVars entries on the stack (no heap traffic);
/// Ad2 nests it for exact second derivatives by forward-over-forward directional passes:
/// value = Ad1 (value and gradient), derivative = one Ad1 (directional derivative along the
/// seeded variable and its gradient, i.e. one Hessian column).
///
/// FixedAd1<NV> / FixedAd2<NV, NN> are the compile-time sized variants used for the Lagrangian
/// Hessians: FixedAd2 seeds all NN nonlinear variables at once (outer level) over NV variables
/// (inner level), so one evaluation gives the NN Hessian columns ∂²g / ∂x_nl ∂x (NN x NV).
/// Fixed sizes avoid the size checks and the copies of the max-size buffers of the dynamic
/// types, which dominated the Hessian time.

#include <type_traits>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace spot_wbc {

/// Largest number of variables one constraint element may depend on.
inline constexpr int kMaxElementVars = 40;

using AdVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxElementVars, 1>;
using Ad1 = Eigen::AutoDiffScalar<AdVector>;
using Ad2 = Eigen::AutoDiffScalar<Eigen::Matrix<Ad1, 1, 1>>;

template <int NV>
using FixedAd1 = Eigen::AutoDiffScalar<Eigen::Matrix<double, NV, 1>>;
template <int NV, int NN>
using FixedAd2 = Eigen::AutoDiffScalar<Eigen::Matrix<FixedAd1<NV>, NN, 1>>;

template <class T>
struct IsAutoDiff : std::false_type {};
template <class D>
struct IsAutoDiff<Eigen::AutoDiffScalar<D>> : std::true_type {};

/// Value of a double or (nested) AutoDiff scalar (for branches on values).
inline double ScalarValue(double x) { return x; }
template <class D>
double ScalarValue(const Eigen::AutoDiffScalar<D>& x) {
  return ScalarValue(x.value());
}

/// A constant of type T (zero derivatives at every level).
template <class T>
inline T constant(double c) {
  if constexpr (IsAutoDiff<T>::value) {
    return T(constant<typename T::Real>(c));
  } else {
    return T(c);
  }
}

/// Seeds x (n values) as FixedAd2 variables: inner gradient e_i, outer direction e_c for the
/// c-th entry of `nonlinear` (local indices, at most NN of them). @pre n <= NV.
template <int NV, int NN>
void SeedSecondOrder(const double* x, int n, const int* nonlinear, int n_nonlinear,
                     FixedAd2<NV, NN>* out) {
  using Inner = FixedAd1<NV>;
  for (int i = 0; i < NV; ++i) {
    const double xi = i < n ? x[i] : 0.0;
    Inner v(xi, Eigen::Matrix<double, NV, 1>::Unit(i));
    out[i].value() = v;
    for (int c = 0; c < NN; ++c) {
      out[i].derivatives()(c) = Inner(c < n_nonlinear && nonlinear[c] == i ? 1.0 : 0.0,
                                      Eigen::Matrix<double, NV, 1>::Zero());
    }
  }
}

}  // namespace spot_wbc

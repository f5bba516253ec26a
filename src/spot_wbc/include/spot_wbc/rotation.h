#pragma once
/// @file
/// Rotation-vector (exponential coordinates) parametrization of the body orientation, templated
/// for automatic differentiation.
///
/// The base orientation at every knot is R = R_h Exp(phi): R_h = Rz(heading) is the step's
/// constant heading frame and phi in R^3 the rotation vector relative to it. The orientation
/// constraint bounds |phi| <= 0.1 rad, and Exp is a diffeomorphism for |phi| < pi, so the
/// parametrization has no singularity anywhere in the feasible set (no unit-norm constraint, no
/// gimbal lock). Small angles use Taylor series in |phi|^2 (no sqrt at 0), so first and second
/// derivatives stay exact at phi = 0.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "spot_wbc/autodiff.h"

namespace spot_wbc {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <class T>
Mat3<T> skew(const Vec3<T>& v) {
  Mat3<T> s;
  const T z = constant<T>(0.0);
  s << z, -v.z(), v.y(), v.z(), z, -v.x(), -v.y(), v.x(), z;
  return s;
}

/// Exp: so(3) -> SO(3), Rodrigues' formula with series below |phi|^2 = 1e-4.
template <class T>
Mat3<T> RotationExp(const Vec3<T>& phi) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T t2 = phi.squaredNorm();
  T a, b;  // a = sin(t)/t, b = (1 - cos t)/t^2
  if (ScalarValue(t2) < 1e-4) {
    a = constant<T>(1.0) - t2 / 6.0 + t2 * t2 / 120.0 - t2 * t2 * t2 / 5040.0;
    b = constant<T>(0.5) - t2 / 24.0 + t2 * t2 / 720.0 - t2 * t2 * t2 / 40320.0;
  } else {
    const T t = sqrt(t2);
    a = sin(t) / t;
    b = (constant<T>(1.0) - cos(t)) / t2;
  }
  const Mat3<T> k = skew(phi);
  Mat3<T> r = k * a + (k * k) * b;
  for (int i = 0; i < 3; ++i) r(i, i) += constant<T>(1.0);
  return r;
}

/// Rotation about a fixed unit axis by angle q.
template <class T>
Mat3<T> AxisRotation(const Eigen::Vector3d& axis, const T& q) {
  using std::cos;
  using std::sin;
  const Mat3<T> k = skew<double>(axis).template cast<T>();
  Mat3<T> r = k * sin(q) + (k * k) * (constant<T>(1.0) - cos(q));
  for (int i = 0; i < 3; ++i) r(i, i) += constant<T>(1.0);
  return r;
}

/// vee((R - R^T) / 2) = sin(angle) * axis: zero iff R = I for angles below pi. Used as the
/// on-manifold residual of the orientation velocity consistency (no logarithm needed).
template <class T>
Vec3<T> RotationSineVector(const Mat3<T>& r) {
  return Vec3<T>((r(2, 1) - r(1, 2)) * 0.5, (r(0, 2) - r(2, 0)) * 0.5, (r(1, 0) - r(0, 1)) * 0.5);
}

/// Log: SO(3) -> so(3) for doubles (angles below pi), used for initial guesses and output.
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& r);

/// Rz(yaw).
Eigen::Matrix3d YawRotation(double yaw);

}  // namespace spot_wbc

#pragma once
/// @file
/// Where each per-knot quantity of the step NLP lives in the stacked variable vector.
///
/// Variable sets (N = knots, n = 0..N-1):
///   "q"   N x 18: base position p (3, world), rotation vector phi (3, relative to the heading
///                 frame R_h, R = R_h Exp(phi)), joints (12, spot_kinematics order)
///   "v"   N x 18: base-origin linear velocity (3, world), angular velocity (3, world), joint
///                 rates (12)
///   "h"   N - 1 : time steps
///   "f"   N x 12: contact forces per foot FL, FR, RL, RR, scaled: f / (m g) (dimensionless)
///   "r", "rd", "rdd"  N x 3: CoM, its velocity and acceleration (world)
///   "H", "Hd"        N x 3: angular momentum about the CoM and its rate, scaled by 1 / m

namespace spot_wbc {

inline constexpr int kQSize = 18;
inline constexpr int kVSize = 18;
inline constexpr double kGravity = 9.81;

struct StepLayout {
  int knots = 0;
  int q0 = 0, v0 = 0, h0 = 0, f0 = 0, r0 = 0, rd0 = 0, rdd0 = 0, H0 = 0, Hd0 = 0;

  [[nodiscard]] int q(int n, int i) const { return q0 + kQSize * n + i; }
  [[nodiscard]] int p(int n, int i) const { return q(n, i); }
  [[nodiscard]] int phi(int n, int i) const { return q(n, 3 + i); }
  [[nodiscard]] int joint(int n, int j) const { return q(n, 6 + j); }
  [[nodiscard]] int v(int n, int i) const { return v0 + kVSize * n + i; }
  [[nodiscard]] int h(int n) const { return h0 + n; }
  [[nodiscard]] int f(int n, int leg, int c) const { return f0 + 12 * n + 3 * leg + c; }
  [[nodiscard]] int r(int n, int c) const { return r0 + 3 * n + c; }
  [[nodiscard]] int rd(int n, int c) const { return rd0 + 3 * n + c; }
  [[nodiscard]] int rdd(int n, int c) const { return rdd0 + 3 * n + c; }
  [[nodiscard]] int H(int n, int c) const { return H0 + 3 * n + c; }
  [[nodiscard]] int Hd(int n, int c) const { return Hd0 + 3 * n + c; }
};

}  // namespace spot_wbc

#pragma once
/// @file
/// Options of the per-step whole-body centroidal trajectory optimization (paper sec. IV-C).
/// Every field has its default documented; the defaults are the paper's numbers where it gives
/// one.

#include "spot_wbc/ipopt_solver.h"

namespace spot_wbc {

struct CostWeights {
  double base_position = 10.0;   ///< Q on base x, y, z deviation from the reference (Spot port: 10)
  double base_orientation = 10.0;  ///< Q on the rotation vector deviation
  double joint = 5.0;            ///< Q on joint angle deviation (Spot port: 5)
  double end_factor = 10.0;      ///< the paper's x10 on q_0 and q_{N-1} (constant: ends are hard)
  double base_linear_velocity = 0.1;   ///< V on base linear velocity
  double base_angular_velocity = 0.1;  ///< V on base angular velocity
  double joint_velocity = 0.01;        ///< V on joint rates
  /// Beyond the paper: a small regularization of the contact forces, on f / (m g), so that the
  /// force distribution among the stance feet is unique. 0 disables it.
  double force = 1e-3;
};

/// Which second derivatives go into the Lagrangian Hessian (when IpoptOptions::exact_hessian).
enum class HessianModel {
  /// Every block's exact second derivatives (the kinematic chain by per-leg AutoDiff).
  kExact,
  /// Without the second derivatives of the kinematic-chain blocks (com_kinematics,
  /// centroidal_momentum, stance_feet, swing_clearance); exact for all other blocks and the
  /// costs. Gauss-Newton-like for those blocks: their values and Jacobians stay exact, so the
  /// solution and its tolerances are the same, only the Newton steps differ (measured: the
  /// same iteration counts, docs/benchmarks_spot_wbc.md).
  kPartial,
};

[[nodiscard]] const char* toString(HessianModel m);

struct WbcOptions {
  int knots = 10;            ///< N (paper: 10); >= 4
  double duration = 1.5;     ///< T in s (paper: 1.5)
  double mu = 1.0;           ///< friction pyramid coefficient (paper: 1)
  double h_min_factor = 0.5;   ///< h_n >= h_min_factor T / N (paper: 0.5)
  double h_max_factor = 2.0;   ///< h_n <= h_max_factor T / N (paper: 2)
  double total_time_slack = 0.1;  ///< sum h in [(1 - s) T, (1 + s) T] (paper: 0.1)
  double force_max_factor = 4.0;  ///< f_z <= force_max_factor m g in stance (paper: 4)
  double orientation_bound = 0.1;  ///< rad, angle between body and step heading (paper: 0.1)
  double com_margin = 0.03;  ///< m, CoM ground projection inside the shrunk support polygon
  double mid_clearance = 0.1;   ///< m, swing foot sole above its stones at knot N/2 (paper: 0.1)
  double min_clearance = 0.02;  ///< m, swing foot sole above its stones at the other interior knots
  /// CoM height above the mean stance foothold >= this factor x its height at q_0 (the paper's
  /// r_z >= 0.5 q_{0,z}, made relative to the ground).
  double com_height_factor = 0.5;
  /// Tolerance of the end-state checks (stance feet on footholds, etc.) before solving.
  double end_state_tol = 1e-6;
  CostWeights weights;
  IpoptOptions ipopt;
  /// Second derivatives used with the exact-Hessian Ipopt mode (default: partial, which is
  /// ~2x faster per step at equal iteration counts on the benchmark).
  HessianModel hessian = HessianModel::kPartial;
  /// Warm start each step from the last solved step with the same swing leg, shifted to the new
  /// step (its deviation from the interpolated reference is reused); else the interpolation.
  bool warm_start = true;
};

}  // namespace spot_wbc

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
  /// Beyond the paper: a regularization of the contact forces, on f / (m g), so that the force
  /// distribution among the stance feet is unique and spread. Why 0.1 (was 1e-3): at 1e-3 the
  /// NLP (no torque limits) put 330-420 N on single feet at the knots around touchdown, whose
  /// static joint torques reached 2.9x the hip_y effort; 0.1 gives 1.4x on the default terrain
  /// (1 and 10: 1.2x and 1.6x, but Spot fell earlier, measured). 0 disables it.
  double force = 0.1;
  /// Beyond the paper: a regularization of the contact forces' moment about the CoM, on Hd / m
  /// (m^2/s^2) at every knot. Why (issue 12): the trapezoidal rule constrains only the moment's
  /// integral over each interval, and the solutions alternated it between knots (-31 to +27 N m
  /// within one interval on a straight walk) while the body's angular momentum stayed ~0.1
  /// kg m^2/s: Euler's law broke by up to 66 N m between the knots of the dense reference.
  /// 0.1: 11.6 N m (1 and 10: 15.9 and 16.1 N m; DenseReference test, measured). 0 disables it.
  double angular_momentum_rate = 0.1;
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

[[nodiscard]] const char* ToString(HessianModel m);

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
  /// The swing foot stays on its old foothold (in contact, may carry force) at knots
  /// 0..liftoff_knot-1 and is in the air at knots liftoff_knot..N-2 (paper: 1, lift-off right
  /// after knot 0). Why 3: with lift-off at knot 1 the whole weight shift into the stance
  /// triangle happened in the first interval (0.15-0.3 s, up to 12 cm of CoM travel on the
  /// default terrain, measured): the PD-tracked body lagged 4-5 cm, a stance foot unloaded and
  /// Spot fell at t = 8.4 s. 1 <= liftoff_knot <= N/2 (the mid-clearance knot stays in the air).
  int liftoff_knot = 3;
  /// The swing foot is on its new foothold (in contact) at knots N-1-landing_knots..N-1 (paper:
  /// 0, touchdown at knot N-1). Why 2: the end stance's fixed configuration has its CoM up to
  /// 10 cm from the stance triangle; with touchdown at N-1 the CoM crossed that in the last
  /// interval on three feet (forward Euler lets r jump by h rd), asking 1.9x the hip_y effort
  /// at knot N-3 (measured). N-1-landing_knots > N/2 (the mid-clearance knot stays in the air).
  int landing_knots = 2;
  /// Beyond the paper: every step starts and ends at rest, CoM velocity rd_0 = rd_{N-1} = 0 and
  /// angular momentum H_{N-1} = 0 (the paper fixes rd_0z only). Why: rd_{N-1} and H_{N-1} enter
  /// no other constraint (forward Euler), so the forces of knot N-2 were free and the force cost
  /// drove them to ~0: 0.2-0.3 s of planned free fall at the end of every step (sum f_z 15-40 N
  /// instead of m g = 494 N, measured on the default terrain), which the feed-forward then
  /// applied; and consecutive steps joined with a jump of the CoM velocity.
  /// The ends are also in equilibrium: rdd = 0 and Hd = 0 at knots 0 and N-1, so the CoM
  /// accelerations and the moments of consecutive steps join continuously (the forces of knot
  /// N-1 enter the dynamics since the integration is exact, no longer forward Euler).
  bool rest_at_ends = true;
  /// Beyond the paper: the swing foot carries no force at its last knot on the old foothold
  /// (liftoff_knot - 1, if >= 1) and at its touchdown knot (N-1-landing_knots, if landing_knots
  /// >= 1). Why: the forces are linear in time between knots, so a foot that lifts off at knot
  /// liftoff_knot - 1 while loaded there would carry force in the air over the next interval;
  /// unloaded, it is on its foothold for as long as it carries force (the dense reference
  /// holds it there exactly).
  bool unload_at_switch = true;
  /// Beyond the paper: joint-torque limits (group "joint_torque"). > 0: at every knot, for
  /// every leg in contact, the static torques of its joints (gravity compensation of the leg's
  /// bodies minus J_foot^T f: the joint rows of spot_sim's feed-forward) within
  /// ratio x the URDF effort (45 / 45 / 115 N m); <= 0: off. The dynamic terms (M qdd + C)
  /// are left out, as in the feed-forward the simulator applies; ratio < 1 leaves them and the
  /// PD feedback headroom. Why 0.8 (was off): planned static torques 1.3x -> 0.85-0.89x the
  /// effort on the dense reference (the limit holds at the knots), field benchmark 28 -> 30 / 30
  /// (with the pipeline's hold_last_forces), at ~1.3x the CPU per step (spot_wbc_bench median
  /// 74 -> 96 ms; docs/benchmarks_spot_wbc.md).
  double torque_limit_ratio = 0.8;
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

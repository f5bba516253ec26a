#pragma once
/// @file
/// Options of the Bullet world, the contacts and the joint PD controller. Every field has its
/// default and the reason for it in the comment; docs/formats.md lists them as written to the
/// summary JSON (simOptionsToJson() in sim_io.h).

#include <string>

namespace spot_sim {

/// The Bullet world (btMultiBodyDynamicsWorld + btMultiBodyConstraintSolver, sequential impulse).
struct WorldOptions {
  double gravity = 9.81;        ///< m/s^2, along -z
  /// s, one stepSimulation(time_step, 0): fixed step, no substeps. 2 ms (MuJoCo's default):
  /// the implicit PD is stable at any step, and 2 ms halves the cost of 1 ms (23x instead of 12x
  /// real time on one core) with the same success and landing errors on the field benchmark
  /// (docs/benchmarks_spot_sim.md).
  double time_step = 2e-3;
  double pit_floor_z = -1.0;    ///< m, a static plane far below the stones; a foot or body on it
                                ///< means Spot fell into the pit
  int solver_iterations = 50;   ///< PGS iterations per step (pybullet's default). The PD rows
                                ///< keep PGS from its early exit, so this sets the cost; 15 or
                                ///< fewer let the 4-step walk fail (bench/, docs/benchmarks_spot_sim.md)
  double contact_erp = 0.08;    ///< btContactSolverInfo::m_erp2, penetration correction per step
                                ///< of multibody contacts (pybullet's default)
  double friction_erp = 0.2;    ///< m_frictionERP (pybullet's default)
  double joint_limit_erp = 0.2; ///< m_erp: non-contact constraints (joint limits)
  double linear_slop = 1e-5;    ///< m, m_linearSlop: allowed penetration (pybullet's default)
  double warmstarting = 0.85;   ///< m_warmstartingFactor: contact impulses of the last step
                                ///< start the solve (Bullet's default; pybullet uses 0.1)
  /// m_articulatedWarmstartingFactor with SOLVER_USE_ARTICULATED_WARMSTARTING: the PD and
  /// joint-limit rows start from their last impulse too. Without it the 12 PD rows start cold
  /// every step and PGS never reaches residual_threshold (2x slower, same result).
  double articulated_warmstarting = 0.85;
  double residual_threshold = 1e-7;  ///< m_leastSquaresResidualThreshold: PGS early exit
};

/// Contact material. Bullet multiplies the two bodies' frictions, so the robot's colliders get
/// friction 1 and the stones get `friction`: the foot-stone Coulomb coefficient is `friction`.
struct ContactOptions {
  double friction = 0.8;        ///< mu foot-stone (issue default; Menagerie Spot uses 0.8 too)
  double restitution = 0.0;     ///< no bounce
  bool cone_friction = false;   ///< false: two orthogonal friction rows, each |f_t| <= mu f_n
                                ///< (Bullet's SOLVER_DISABLE_IMPLICIT_CONE_FRICTION; bullet3
                                ///< issue #1473: quadrupeds slid with the implicit cone)
  double stone_margin = 5e-4;   ///< m, collision margin of a stone's convex hull. Bullet inflates
                                ///< hulls by their margin, so each prism is built margin lower and
                                ///< its top surface lies at the stone's z exactly
  double contact_distance = 2e-3;  ///< m, a manifold point at distance <= this counts as contact
  double foot_tolerance = 3e-3;    ///< m, a contact point within foot_radius + this of a foot
                                   ///< centre is a foot contact (the shin cylinder ends above it)
};

/// How the PD law is integrated.
enum class PdMode {
  /// tau = Kp (q* - q') + Kd (v* - v') + tau_ff at the END-of-step state q' = q + dt v', v'
  /// (backward Euler), clamped to the effort limits, solved by Bullet's constraint solver together
  /// with the contacts (one 1-DoF row per joint, impulse bounds +-effort*dt, CFM 1/(dt (Kp dt + Kd))).
  /// Unconditionally stable for any gains; the torque actually applied is read back from the row
  /// impulse. Default: at dt = 1 ms the explicit law with the paper's Kd = 100 is beyond its
  /// stability limit on the swing knee (dt Kd / I = 1e-3 * 100 / 0.015 = 6.5 > 2), see README.
  kImplicit,
  /// tau from the state at the start of the step, clamped, applied with addJointTorque (the
  /// textbook discrete PD). Kept for comparison: at the paper's gains and 1 ms it chatters, e.g.
  /// the standing hip_x joints hit +-45 N m every step at 0.36 rad/s (measured).
  kExplicit,
};

struct ControllerOptions {
  double kp = 2000.0;           ///< N m / rad (paper sec. IV-D)
  double kd = 100.0;            ///< N m s / rad (paper sec. IV-D)
  /// Hz: rate at which the references q*, v*, tau_ff are sampled from the trajectory and then held
  /// (zero-order hold); the PD feedback itself runs every physics step, as a joint servo does.
  /// The paper's PD "tracks the positions and velocities at 32 Hz"; default 1000.
  double rate = 1000.0;
  /// Add tau_ff = gravity compensation - J^T f from the trajectory's contact forces (needs
  /// JointTrajectory::contact_force; without it only gravity compensation of the legs is used).
  bool feedforward = false;
  PdMode mode = PdMode::kImplicit;
  /// N m s / rad, extra viscous joint damping (explicit). Bullet's btMultibodyLink::m_jointDamping
  /// is never applied by btMultiBody, so joint damping exists only through this field (default 0:
  /// Kd is the only joint damping). Link linear/angular damping (btMultiBody default 0.04) is 0.
  double joint_damping = 0.0;
};

struct SimOptions {
  WorldOptions world;
  ContactOptions contact;
  ControllerOptions controller;
  std::string urdf_path;        ///< empty: spot_kinematics::defaultUrdfPath()
};

[[nodiscard]] const char* toString(PdMode mode);

}  // namespace spot_sim

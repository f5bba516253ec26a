#pragma once
/// @file
/// Options of the simulated robot: the Bullet world, the contacts, the joint servo, the sensors
/// and the perturbations. Every field has its
/// default and the reason for it in the comment; docs/formats.md lists them as written to the
/// summary JSON (simOptionsToJson() in sim_io.h).

#include <string>
#include <vector>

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
  double friction = 0.8;        ///< mu foot-stone, the SIMULATOR's (Menagerie Spot uses 0.8);
                                ///< planners use a lower one (spot_pipeline: WBC mu 0.5 < 0.8/sqrt 2)
  double restitution = 0.0;     ///< no bounce
  /// true (default): Bullet's implicit friction cone, |f_t| <= mu f_n in every direction
  /// (btMultiBodyConstraintSolver::resolveConeFrictionConstraintRows). false: two orthogonal
  /// friction rows each bounded by mu f_n, a box whose diagonals allow sqrt(2) mu (measured
  /// 1.13 at mu 0.8 in issue 11; bullet3 #1473 chose it because quadrupeds slid with the cone).
  bool cone_friction = true;
  double stone_margin = 5e-4;   ///< m, collision margin of a stone's convex hull. Bullet inflates
                                ///< hulls by their margin, so each prism is built margin lower and
                                ///< its top surface lies at the stone's z exactly
  double contact_distance = 2e-3;  ///< m, a manifold point at distance <= this counts as contact
  double foot_tolerance = 3e-3;    ///< m, a contact point within foot_radius + this of a foot
                                   ///< centre is a foot contact (the shin cylinder ends above it)
  /// Collisions between the upper and lower legs of different legs (a lower leg hitting another
  /// leg). The body, the hip links and the links of one leg never collide with each other (they
  /// overlap at the joints).
  bool self_collision = true;
};

/// How the servo's PD law is integrated.
enum class PdMode {
  /// tau = Kp (q* - q') + Kd (v* - v') + tau_ff at the END-of-step state q' = q + dt v', v'
  /// (backward Euler), clamped to the effort limits, solved by Bullet's constraint solver together
  /// with the contacts (one 1-DoF row per joint, impulse bounds +-effort*dt, CFM 1/(dt (Kp dt + Kd))).
  /// Unconditionally stable for any gains; the torque actually applied is read back from the row
  /// impulse. The model of a joint servo whose PD loop runs much faster than the 2 ms step (Spot's
  /// runs on the motor controllers). Default: at dt = 1 ms the explicit law with the paper's
  /// Kd = 100 is beyond its stability limit on the swing knee (dt Kd / I = 1e-3 * 100 / 0.015 =
  /// 6.5 > 2), see README.
  kImplicit,
  /// tau from the state at the start of the step, clamped, applied with addJointTorque (the
  /// textbook discrete PD). Kept for comparison: at the paper's gains and 1 ms it chatters, e.g.
  /// the standing hip_x joints hit +-45 N m every step at 0.36 rad/s (measured).
  kExplicit,
};

/// The robot's joint servo: it executes spot_control::JointCommand (q*, v*, tau_ff and per-joint
/// kp, kd), clamps the torque to the URDF efforts (45/45/115 N m).
struct ServoOptions {
  PdMode mode = PdMode::kImplicit;
  /// N m s / rad, extra viscous joint damping (explicit). Bullet's btMultibodyLink::m_jointDamping
  /// is never applied by btMultiBody, so joint damping exists only through this field (default 0:
  /// Kd is the only joint damping). Link linear/angular damping (btMultiBody default 0.04) is 0.
  double joint_damping = 0.0;
  /// s: a command sent at t reaches the servo at t + command_latency (communication and actuator
  /// latency; rounded up to whole physics steps). 0: the next step.
  double command_latency = 0.0;
};

/// The robot's sensors (SensorData): white noise and constant biases, seeded.
struct SensorOptions {
  unsigned long seed = 1;             ///< noise generator seed
  double encoder_noise = 1e-4;        ///< rad, std of the joint position reading
  double encoder_velocity_noise = 0.01;  ///< rad/s, std of the joint velocity reading
  double gyro_noise = 2e-3;           ///< rad/s, std per sample
  double gyro_bias = 0.0;             ///< rad/s, on each axis (a constant offset)
  double accel_noise = 0.02;          ///< m/s^2, std per sample
  double accel_bias = 0.0;            ///< m/s^2, on each axis
  /// N: a foot's contact switch closes when the normal force on it exceeds this.
  double contact_threshold = 20.0;
};

/// One push on the body: a constant world force at the body's CoM.
struct Push {
  double start = 0.0;      ///< s of simulator time (Simulator::reset is 0; settling included)
  double duration = 0.2;   ///< s
  double force_x = 0.0, force_y = 100.0, force_z = 0.0;  ///< N, world
};

/// Things the controller does not know about.
struct PerturbationOptions {
  /// kg, a payload rigidly on the body at payload_offset (m, body frame, from the body's CoM):
  /// the base's mass grows by it, its inertia by the point mass's parallel-axis term (diagonal
  /// part in the base's principal frame), and its weight's moment about the CoM is applied as a
  /// torque every step (Bullet's gravity acts at the base CoM, which is not moved).
  double payload_mass = 0.0;
  double payload_offset_x = 0.0, payload_offset_y = 0.0, payload_offset_z = 0.0;
  std::vector<Push> pushes;
};

struct SimOptions {
  WorldOptions world;
  ContactOptions contact;
  ServoOptions servo;
  SensorOptions sensors;
  PerturbationOptions perturbation;
  std::string urdf_path;        ///< empty: spot_kinematics::DefaultUrdfPath()
};

[[nodiscard]] const char* ToString(PdMode mode);

/// A lateral push (+-y, the sign random) of |force| N for `duration` s, starting uniformly at
/// random in [t0, t1 - duration] (simulator time); the same seed gives the same push.
[[nodiscard]] Push RandomLateralPush(double force, double duration, double t0, double t1,
                                     unsigned long seed);

}  // namespace spot_sim

#pragma once
/// @file
/// A receding-horizon centroidal MPC (the MIT Cheetah convex MPC of Di Carlo et al., IROS 2018,
/// on the whole robot's centroidal model): over N knots dt apart, the contact forces of the stance
/// feet that keep the CoM and the body's orientation on the reference, from the ESTIMATED state.
///
/// Model (world frame; state x = [Theta, c, w, v], 12): Theta = (roll, pitch, yaw) of the body
/// (ZYX), c the whole-body CoM, w the body's angular velocity, v the CoM velocity;
///   Theta' = Rz(yaw_ref)' w        (small roll and pitch: linearized around the reference yaw)
///   c'     = v
///   w'     = I_k^-1 sum_i (p_i - c_ref,k) x f_i     (lever arms at the reference CoM)
///   v'     = sum_i f_i / m + g
/// m = Model::total_mass (the URDF's 50.34 kg, the mass Bullet simulates and spot_wbc optimizes
/// with) and I_k the composite rigid-body inertia about the CoM at the reference configuration
/// of knot k (spot_kinematics' centroidal map: the legs' momentum from their own motion is
/// left out, as in the Cheetah's model). The forces f_i ON the feet at the contact points p_i are
/// held constant over each interval; the system matrix squares to zero, so the zero-order hold
/// discretization x_{k+1} = A_k x_k + B_k u_k + d is exact: A_k = I + A dt,
/// B_k = (I dt + A dt^2 / 2) B_c, d = (I dt + A dt^2 / 2) [0; 0; 0; g].
///
/// Forces: only the stance feet of each interval are variables (a swing foot's force is zero, not
/// a bound). Each stance foot: min_normal_force <= f_z <= max_normal_force and the four-sided
/// pyramid |f_x|, |f_y| <= mu f_z in world axes (horizontal stones), whose diagonals mu sqrt(2)
/// lie inside the simulator's cone (0.5 sqrt 2 = 0.71 < 0.8, as spot_wbc's planning friction).
///
/// Cost: sum_{k=1..N} |x_k - x_ref,k|^2_Q (the last knot x terminal_weight) + sum_{k<N}
/// |u_k - f_ref,k|^2_R (R = force_weight: the reference's forces, quasi-static or the WBC's,
/// are the forces to stay near). The QP is condensed onto the forces (states eliminated by the
/// dynamics), divided by 2 force_weight (gradients in N), and solved by QpSolver (qp_solver.h),
/// warm-started from the previous solution shifted to the new horizon's times.

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <spot_kinematics/data.h>
#include <spot_kinematics/model.h>

#include "spot_control/joint_trajectory.h"
#include "spot_control/qp_solver.h"

namespace spot_control {

/// The centroidal state (world).
struct CentroidalState {
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();               ///< rad, roll, pitch, yaw (ZYX)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();               ///< m
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, body, world frame
  Eigen::Vector3d com_velocity = Eigen::Vector3d::Zero();      ///< m/s
  /// [rpy; com; angular_velocity; com_velocity].
  [[nodiscard]] Eigen::Matrix<double, 12, 1> vector() const;
};

/// One knot of the horizon: the reference state at t_k and, for the interval [t_k, t_k + dt),
/// the contacts, the contact points, the reference forces and the inertia.
struct CentroidalKnot {
  CentroidalState state;
  std::array<bool, 4> contact{};                    ///< stance over the interval (FL, FR, RL, RR)
  std::array<Eigen::Vector3d, 4> foot{};            ///< contact points (world) of the stance feet
  std::array<Eigen::Vector3d, 4> force{};           ///< reference force ON each foot (world)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  ///< kg m^2, about the CoM, world
};

/// The reference over the horizon: N + 1 knots (the last one's state is the terminal reference;
/// its contacts, feet and forces are not used), the first at start_time.
struct CentroidalHorizon {
  double start_time = 0.0;  ///< s, reference (trajectory) time of knot 0
  std::vector<CentroidalKnot> knots;
};

struct CentroidalMpcOptions {
  int horizon = 16;      ///< N knots (0.64 s at dt 0.04: the crawl's next one or two contact changes)
  double dt = 0.04;      ///< s between knots
  double mu = 0.5;       ///< friction pyramid (diagonals mu sqrt 2 = 0.71 inside the sim's 0.8)
  double min_normal_force = 5.0;    ///< N, every stance foot (keeps it loaded)
  double max_normal_force = 500.0;  ///< N, about m g: one foot may carry the whole robot
  double gravity = 9.81;            ///< m/s^2
  /// Q: weights of the state error per unit^2 (rad, m, rad/s, m/s).
  Eigen::Vector3d weight_rpy{2000.0, 2000.0, 500.0};
  Eigen::Vector3d weight_com{2000.0, 2000.0, 5000.0};
  Eigen::Vector3d weight_angular_velocity{10.0, 10.0, 10.0};
  Eigen::Vector3d weight_com_velocity{50.0, 50.0, 50.0};
  double terminal_weight = 5.0;     ///< factor on Q at the last knot
  /// R per N^2: 100 N off the reference costs as 7 mm of CoM error at one knot. 1e-3 (7 cm) left
  /// a disturbed state 60 % of its error after 1 s (the model's closed-loop test); 1e-5 < 1 %.
  double force_weight = 1e-5;
  QpSolverOptions qp;               ///< the QP solver's options (defaults: qp_solver.h)
  bool warm_start = true;           ///< start the QP at the previous solution, shifted
};

enum class MpcStatus {
  kSolved,           ///< the QP converged
  kInaccurate,       ///< the QP hit its iteration limit: forces usable, residuals larger
  kFailed,           ///< the QP failed (not convex): no forces
};

struct CentroidalMpcResult {
  MpcStatus status = MpcStatus::kFailed;
  /// Forces ON the feet per interval (N entries; zero for the feet not in stance).
  std::vector<std::array<Eigen::Vector3d, 4>> forces;
  /// Predicted states x_0 (the initial state) ... x_N by the model's discrete dynamics.
  std::vector<CentroidalState> states;
  double cost = 0.0;            ///< the QP's objective + the constant part (>= 0)
  int variables = 0;            ///< 3 x stance feet summed over the intervals
  int constraints = 0;          ///< 5 per stance foot and interval
  int qp_iterations = 0;
  int qp_factorizations = 0;
  bool qp_polished = false;     ///< QpResult::polished
  double primal_residual = 0.0; ///< N, the QP's
  double dual_residual = 0.0;
  bool warm_started = false;
  double build_time = 0.0;      ///< s (wall): dynamics, condensing
  double solve_time = 0.0;      ///< s (wall): the QP
  double total_time = 0.0;      ///< s (wall): the whole Solve
  [[nodiscard]] bool is_success() const { return status != MpcStatus::kFailed; }
};

/// The discrete model of one interval: x_{k+1} = A x_k + B u + d, u the 12 forces (FL, FR, RL,
/// RR; a swing foot's columns are there, the MPC does not use them).
struct CentroidalDiscreteModel {
  Eigen::Matrix<double, 12, 12> A;
  Eigen::Matrix<double, 12, 12> B;
  Eigen::Matrix<double, 12, 1> d;
};
/// The model of the interval of `knot` (see the file comment). @pre dt > 0, mass > 0.
[[nodiscard]] CentroidalDiscreteModel DiscretizeCentroidal(const CentroidalKnot& knot, double mass,
                                                           double gravity, double dt);

/// The centroidal state of the robot at (base, q) moving with v (spot_kinematics' velocity:
/// base-origin linear, base angular, joint rates): rpy of the base, the whole-body CoM and its
/// velocity (CoM Jacobian), the base's angular velocity. @param data workspace of model.
[[nodiscard]] CentroidalState CentroidalStateOf(const spot_kinematics::Model& model,
                                                spot_kinematics::Data& data,
                                                const Eigen::Isometry3d& base,
                                                const spot_kinematics::Vector12d& q,
                                                const Eigen::Matrix<double, 18, 1>& v);

/// The horizon of `reference` from t0: knot k at t0 + k dt (held at the trajectory's end);
/// the reference CoM and inertia from the planned base and q, velocities by central
/// differences, contacts / contact forces of each interval from the reference at its midpoint
/// (without a schedule: all feet in stance; without forces: m g shared by the stance feet),
/// contact points the feet's sphere centres minus the radius along z.
/// @throws std::invalid_argument if the reference has no base poses or an option is invalid.
[[nodiscard]] CentroidalHorizon CentroidalHorizonFromTrajectory(
    const spot_kinematics::Model& model, spot_kinematics::Data& data,
    const JointTrajectory& reference, double t0, const CentroidalMpcOptions& options);

class CentroidalMpc {
 public:
  /// @throws std::invalid_argument if mass <= 0 or an option is out of range (horizon < 1,
  ///   dt <= 0, mu <= 0, 0 <= min_normal_force < max_normal_force, weights < 0, force_weight <= 0;
  ///   the QP solver's options).
  CentroidalMpc(double mass, const CentroidalMpcOptions& options = {});

  /// Solves from `x0` over `horizon` (options().horizon + 1 knots). The yaw of x0 is taken within
  /// pi of the reference's (unwrapped). Warm start: the previous solution at the same times.
  /// @throws std::invalid_argument if the horizon has the wrong number of knots.
  [[nodiscard]] CentroidalMpcResult Solve(const CentroidalState& x0,
                                          const CentroidalHorizon& horizon);

  /// Forgets the previous solution (no warm start on the next Solve).
  void Reset();

  /// The QP of the last Solve (for tests and diagnostics): variables are the stance feet's
  /// forces, interval by interval, legs in order, x y z each.
  [[nodiscard]] const QpProblem& last_qp() const { return qp_; }
  [[nodiscard]] const QpResult& last_qp_result() const { return qp_result_; }
  [[nodiscard]] const CentroidalMpcOptions& options() const { return options_; }
  [[nodiscard]] double mass() const { return mass_; }

 private:
  double mass_;
  CentroidalMpcOptions options_;
  QpSolver solver_;
  QpProblem qp_;
  QpResult qp_result_;
  // The previous solution by (interval, leg), for the warm start.
  std::optional<double> previous_start_;
  std::vector<std::array<Eigen::Vector3d, 4>> previous_forces_;
  std::vector<std::array<bool, 4>> previous_contact_;
  std::vector<std::array<Eigen::Matrix<double, 5, 1>, 4>> previous_duals_;
};

}  // namespace spot_control

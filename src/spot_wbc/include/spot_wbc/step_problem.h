#pragma once
/// @file
/// The per-step NLP of paper sec. IV-C built from nlp blocks, its end-state checks, initial
/// guesses and the extraction of a solution.
///
/// Contact schedule: the stance feet are in contact at every knot; the swing foot is on its old
/// foothold at knots 0..liftoff_knot-1 and on its new one from N-1-landing_knots on, in the air
/// in between, and unloaded (zero force) at the last knot before lift-off and at the touchdown
/// knot (WbcOptions::unload_at_switch). The support polygon is the hull of the loaded feet.
/// q_0 = the start stance's configuration and q_{N-1} = the end stance's IK configuration are
/// fixed (variable bounds lower = upper), so consecutive steps join exactly.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "spot_kinematics/model.h"
#include "spot_wbc/centroidal_chain.h"
#include "spot_wbc/constraints/contact_constraints.h"
#include "spot_wbc/nlp/problem.h"
#include "spot_wbc/step.h"
#include "spot_wbc/step_layout.h"
#include "spot_wbc/wbc_options.h"

namespace spot_wbc {

/// The state at one knot, in SI units and world frame.
struct KnotState {
  double t = 0.0;  ///< s from the start of the step
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< base origin
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  ///< base, R = R_h Exp(phi)
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();  ///< rotation vector relative to the heading
  spot_kinematics::Vector12d joints = spot_kinematics::Vector12d::Zero();
  spot_kinematics::Vector18d v = spot_kinematics::Vector18d::Zero();
  std::array<Eigen::Vector3d, kNumLegs> force;  ///< N, world
  /// Foot on its foothold (stance feet always; the swing foot before lift-off and from
  /// touchdown on).
  std::array<bool, kNumLegs> contact{};
  /// Foot may carry force (contact, except the swing foot at the unloaded switch knots,
  /// WbcOptions::unload_at_switch); force is 0 where false.
  std::array<bool, kNumLegs> loaded{};
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero(),
                  com_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_momentum = Eigen::Vector3d::Zero();       ///< kg m^2/s about the CoM
  Eigen::Vector3d angular_momentum_rate = Eigen::Vector3d::Zero();  ///< N m
};

struct StepSolution {
  double heading = 0.0;           ///< yaw of R_h
  std::vector<double> h;          ///< N - 1 time steps
  std::vector<KnotState> knots;   ///< N knots
  [[nodiscard]] double duration() const;
};

class StepProblem {
 public:
  /// @throws std::invalid_argument for an inconsistent spec (feet other than the swing foot
  /// moved, non-finite numbers) or options (knots < 4, duration <= 0, mu < 0, ...).
  StepProblem(const spot_kinematics::Model& model, const CentroidalChain& chain,
              const StepSpec& spec, const WbcOptions& options);

  [[nodiscard]] nlp::Problem& problem() { return problem_; }
  [[nodiscard]] const nlp::Problem& problem() const { return problem_; }
  [[nodiscard]] const StepLayout& layout() const { return layout_; }
  /// [knot][leg]: the foot may carry force (KnotState::loaded).
  [[nodiscard]] const ContactSchedule& contact() const { return contact_; }
  /// [knot][leg]: the foot is on its foothold (KnotState::contact).
  [[nodiscard]] const ContactSchedule& on_foothold() const { return on_foothold_; }
  [[nodiscard]] double heading() const { return heading_; }
  [[nodiscard]] const StepSpec& spec() const { return spec_; }

  /// Violations of the constraints that involve only the fixed ends q_0, q_{N-1} (and of the
  /// interior support triangle being too small for the margin), as groups
  /// "end_state:<group>" with their violation; empty if the ends are consistent.
  [[nodiscard]] std::vector<nlp::GroupViolation> CheckEndStates() const;

  /// The interpolation guess (also the cost's reference posture): base linear in between the
  /// ends plus a constant x-y shift of the body toward the stance triangle's centroid; stance
  /// legs by IK on their footholds; swing foot on a sin-profile arc over its stones by IK;
  /// joints interpolated linearly where IK fails; everything else consistent with q and h.
  [[nodiscard]] const Eigen::VectorXd& reference() const { return reference_; }
  /// The previous step's solution shifted onto this step: its deviation from its own reference
  /// (base position rotated into this heading, orientation and joints as is) added to this
  /// step's reference; its time steps and forces reused. @pre same knots and swing leg.
  [[nodiscard]] Eigen::VectorXd ShiftedGuess(const StepProblem& previous,
                                             const Eigen::VectorXd& previous_x) const;

  [[nodiscard]] StepSolution Extract(const Eigen::VectorXd& x) const;

  /// x from knot configurations (p, phi, joints per knot) and time steps: v by forward
  /// differences, CoM and momenta from the kinematics, forces split over the contacts unless
  /// given (scaled f / (m g), N x 12).
  [[nodiscard]] Eigen::VectorXd CompleteGuess(const std::vector<Eigen::Matrix<double, 18, 1>>& q,
                                              const std::vector<double>& h,
                                              const Eigen::MatrixXd* forces = nullptr) const;

 private:
  void BuildVariables();
  void BuildConstraints();
  void BuildCosts();
  [[nodiscard]] Eigen::Matrix<double, 18, 1> EndConfiguration(const StanceState& s) const;

  const spot_kinematics::Model& model_;
  const CentroidalChain& chain_;
  StepSpec spec_;
  WbcOptions options_;
  double heading_ = 0.0;
  Eigen::Matrix3d heading_rotation_ = Eigen::Matrix3d::Identity();
  StepLayout layout_;
  ContactSchedule contact_;      ///< loaded
  ContactSchedule on_foothold_;  ///< on the foothold
  std::vector<std::array<Eigen::Vector3d, 4>> contact_points_;
  std::vector<std::vector<Eigen::Vector2d>> polygons_;
  nlp::Problem problem_;
  Eigen::VectorXd reference_;
};

enum class StepStatus {
  kSuccess,        ///< solved; every constraint satisfied to the tolerance
  kInfeasible,     ///< the hard-ended step is infeasible (end-state check or Ipopt)
  kNotConverged,   ///< iteration / time limit or solver failure; violated groups reported
};

[[nodiscard]] const char* ToString(StepStatus s);

struct StepResult {
  StepStatus status = StepStatus::kNotConverged;
  std::string ipopt_status;       ///< Ipopt's return status name ("not_run" after a failed check)
  int iterations = 0;
  double solve_ms = 0.0;          ///< Ipopt wall time
  double total_ms = 0.0;          ///< build + guess + solve (wall time)
  double cpu_ms = 0.0;            ///< build + guess + solve, CPU time of the calling thread
  double solve_cpu_ms = 0.0;      ///< CPU time in Ipopt, of which in the Hessian / Jacobian /
  double hessian_cpu_ms = 0.0;    ///< function callbacks (SolveResult)
  double jacobian_cpu_ms = 0.0;
  double function_cpu_ms = 0.0;
  double constraint_violation = 0.0;
  double objective = 0.0;
  /// Groups violated by more than the tolerance, largest first (empty on success).
  std::vector<nlp::GroupViolation> violated;
  StepSolution solution;
  Eigen::VectorXd x;              ///< final NLP point
  [[nodiscard]] bool is_success() const { return status == StepStatus::kSuccess; }
  /// "infeasible: support_polygon violated by 0.012 (row 3); ..." or "success".
  [[nodiscard]] std::string message() const;
};

/// Warm-start source: a solved step problem and its solution.
struct WarmStart {
  std::shared_ptr<const StepProblem> problem;
  Eigen::VectorXd x;
};

/// Builds, checks and solves one step. @param warm optional same-swing-leg previous step.
/// @param problem_out receives the built problem (for warm starts and tests) if non-null.
[[nodiscard]] StepResult SolveStep(const spot_kinematics::Model& model, const CentroidalChain& chain,
                                   const StepSpec& spec, const WbcOptions& options,
                                   const WarmStart* warm = nullptr,
                                   std::shared_ptr<const StepProblem>* problem_out = nullptr);

}  // namespace spot_wbc

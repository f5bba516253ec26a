#pragma once
/// @file
/// The whole gait: one step NLP after the other (each warm-started), the joined knot
/// trajectory, its dense cubic-Hermite resampling for control, and the trajectory file
/// (docs/formats.md, "Whole-body trajectory").

#include <functional>
#include <string>
#include <vector>

#include "spot_kinematics/model.h"
#include "spot_wbc/step_problem.h"

namespace spot_wbc {

struct GaitPlanResult {
  std::vector<StepSpec> specs;
  std::vector<StepResult> steps;
  std::vector<double> step_start;  ///< global time of each step's knot 0 (s)
  [[nodiscard]] bool all_success() const;
  [[nodiscard]] int failures() const;
  [[nodiscard]] double duration() const;
};

/// Called after every step: (step index, number of steps, result).
using StepCallback = std::function<void(int, int, const StepResult&)>;

/// Solves every step in order. A failed step does not stop the plan: the next step starts from
/// the fixed end state anyway (the stance's IK configuration), and the failure stays reported.
[[nodiscard]] GaitPlanResult PlanGaitTrajectory(const spot_kinematics::Model& model,
                                                const std::vector<StepSpec>& steps,
                                                const WbcOptions& options,
                                                const StepCallback& callback = {});

struct DenseSample {
  double t = 0.0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  spot_kinematics::Vector12d joints = spot_kinematics::Vector12d::Zero();
  spot_kinematics::Vector18d v = spot_kinematics::Vector18d::Zero();  ///< derivative of the spline
  /// The planned CoM at t and its derivatives (DenseReference; zero from ResampleTrajectory).
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_velocity = Eigen::Vector3d::Zero(),
                  com_acceleration = Eigen::Vector3d::Zero();
};

/// Interpolation of the knots alone (no dynamics; the reference before DenseReference, kept for
/// comparisons): cubic Hermite in (p, phi, joints) per step (phi in the step's heading frame), knot slopes by
/// central differences over the neighbouring knots (across step junctions too, so the curve is
/// C1 there), zero at the very first and last knot. Samples t = 0, 1/rate, ... <= duration.
/// @throws std::invalid_argument if rate_hz <= 0 or the plan is empty.
[[nodiscard]] std::vector<DenseSample> ResampleTrajectory(const GaitPlanResult& plan,
                                                          double rate_hz = 1000.0);

/// The dense reference taken from the optimizer's solution, consistent with its dynamics:
///  - CoM: per knot interval the cubic that the exact integration of com_dynamics defines
///    (r_n, rd_n, rdd_n, rdd_{n+1}: m r'' = sum f + m g at every instant for the contact
///    forces linear in time between the knots, as spot_pipeline feeds them forward);
///  - orientation: the cubic Hermite of ResampleTrajectory (phi in the step's heading frame);
///  - feet: every foot that is on its foothold at both ends of a knot interval
///    (KnotState::contact) is held exactly on it over the interval (sphere centre = foothold +
///    radius); a swing foot in the air follows the cubic Hermite of its knot positions (FK of
///    the knots), with zero velocity at the knots where it leaves or reaches its foothold;
///  - base position so that the whole-body CoM equals the planned CoM, and every leg's joints
///    by analytic IK on its foot (a fixed-point iteration: the legs' joints move the CoM;
///    converged to 1e-10 m), the knee-backward branch; a leg whose IK fails keeps the
///    Hermite joints (none did on the benchmarks);
///  - v: central differences of the samples (one-sided at the ends), on SO(3) for the
///    orientation.
/// At the knots this reproduces the solution (to the NLP's tolerances). Samples t = 0,
/// 1/rate, ... <= duration; a sample at a step junction belongs to the step that starts there.
/// @throws std::invalid_argument if rate_hz <= 0, the plan is empty or specs and steps differ.
[[nodiscard]] std::vector<DenseSample> DenseReference(const spot_kinematics::Model& model,
                                                      const GaitPlanResult& plan,
                                                      double rate_hz = 1000.0);

/// The trajectory file's JSON text (docs/formats.md).
[[nodiscard]] std::string TrajectoryToJson(const spot_kinematics::Model& model,
                                           const GaitPlanResult& plan, const WbcOptions& options,
                                           const std::vector<DenseSample>& dense, double rate_hz);

/// SO(3) left Jacobian: d/dt Exp(phi) = [J_l(phi) phi_dot]x Exp(phi).
[[nodiscard]] Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi);

}  // namespace spot_wbc

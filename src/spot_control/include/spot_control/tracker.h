#pragma once
/// @file
/// The joint-level tracker of a reference trajectory on the robot's sensors: the controller that
/// spot_pipeline runs against spot_sim's robot. Every sensor sample updates the state estimator
/// (state_estimator.h); at `rate` the reference is sampled, corrected by the posture feedback on
/// the ESTIMATED body pose (posture_feedback.h) and given feed-forward torques (feedforward.h) at
/// the estimated orientation and the measured joints; the command is held in between.
/// With `mpc`, the contact forces of the feed-forward come from the centroidal MPC
/// (centroidal_mpc.h) solved at mpc_rate on the estimated state, instead of the reference's.
/// It reads nothing but SensorData (no ground truth) and the reference (a plan).

#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <spot_kinematics/model.h>

#include "spot_control/centroidal_mpc.h"
#include "spot_control/joint_trajectory.h"
#include "spot_control/posture_feedback.h"
#include "spot_control/robot_interface.h"
#include "spot_control/state_estimator.h"

namespace spot_control {

struct TrackerOptions {
  double kp = 2000.0;  ///< N m / rad, every joint (paper sec. IV-D)
  double kd = 100.0;   ///< N m s / rad, every joint (paper sec. IV-D)
  /// Hz: rate at which q*, v*, tau_ff are recomputed from the reference and then held (zero-order
  /// hold); the servo runs its PD every physics step. The paper's PD "tracks the positions and
  /// velocities at 32 Hz"; default 1000.
  double rate = 1000.0;
  /// tau_ff = gravity compensation - J^T f of the reference's contact forces (without forces in
  /// the reference: the legs' gravity compensation only). Off: tau_ff = 0.
  bool feedforward = true;
  double gravity = 9.81;  ///< m/s^2, for the feed-forward
  PostureOptions posture;
  EstimatorOptions estimator;
  /// The estimator trusts a foot as stance only where the contact switch and the reference's
  /// contact schedule agree (Bledt et al. weight by the schedule too). Off: the switches alone.
  bool estimator_uses_schedule = true;
  /// The feed-forward's contact forces from the centroidal MPC on the estimated state (CoM,
  /// orientation, their velocities; the stance feet where the estimator has them), re-solved at
  /// mpc_rate and held in between (a foot that leaves stance drops its force at once); the
  /// reference's forces where the MPC fails or the reference has no base poses. Needs
  /// feedforward. Off: the reference's forces (the gait tracker as it was).
  bool mpc = false;
  double mpc_rate = 50.0;  ///< Hz, MPC solves (in the robot's clock)
  CentroidalMpcOptions mpc_options;
};

/// What the MPC did over a run (TrackerOptions::mpc).
struct MpcTrackerStats {
  int solves = 0;
  int inaccurate = 0;   ///< the QP hit its iteration limit (its forces were used)
  int failures = 0;     ///< no forces: the reference's were used
  std::vector<double> solve_times;  ///< s (wall), every solve's CentroidalMpcResult::total_time
  std::vector<int> iterations;      ///< every solve's QP iterations
};

class TrajectoryTracker {
 public:
  /// `reference` must outlive the tracker. @throws std::invalid_argument if the reference is
  /// invalid or an option is out of range (gains < 0, rate <= 0, estimator options).
  TrajectoryTracker(const spot_kinematics::Model& model, const JointTrajectory& reference,
                    const TrackerOptions& options = {});

  /// The robot stands at `start_base` (known: where it was placed, the plan's start pose); the
  /// estimator starts there with the encoders' joints.
  void reset(const Eigen::Isometry3d& start_base, const SensorData& sensors);

  /// One sensor sample. The reference is taken at t_ref (trajectory time); with `hold` the
  /// reference's first knot is held at rest (settling before the walk: no posture feedback).
  /// Returns the command to send now.
  [[nodiscard]] const JointCommand& update(const SensorData& sensors, double t_ref, bool hold = false);

  [[nodiscard]] const BaseEstimate& estimate() const { return estimator_.estimate(); }
  [[nodiscard]] const JointCommand& command() const { return command_; }
  [[nodiscard]] const TrackerOptions& options() const { return options_; }
  [[nodiscard]] const MpcTrackerStats& mpc_stats() const { return mpc_stats_; }
  /// The forces the last feed-forward used from the MPC (ON the feet, world), if any.
  [[nodiscard]] const std::optional<std::array<Eigen::Vector3d, 4>>& mpc_forces() const {
    return mpc_forces_;
  }

 private:
  const spot_kinematics::Model& model_;
  const JointTrajectory& reference_;
  TrackerOptions options_;
  StateEstimator estimator_;
  PostureFeedback posture_;
  JointCommand command_;
  std::optional<double> next_update_;  // sensor time of the next reference update
  // The MPC (TrackerOptions::mpc).
  std::unique_ptr<CentroidalMpc> mpc_;
  std::unique_ptr<spot_kinematics::Data> mpc_data_;
  std::optional<double> next_mpc_;
  std::optional<std::array<Eigen::Vector3d, 4>> mpc_solution_;  // first interval's forces
  std::optional<std::array<Eigen::Vector3d, 4>> mpc_forces_;
  MpcTrackerStats mpc_stats_;
  void UpdateMpc(const SensorData& sensors, double t_ref);
};

}  // namespace spot_control

#pragma once
/// @file
/// The closed loop of a run: the robot (Simulator) and the controller (spot_control's
/// TrajectoryTracker) connected only through the robot's interface: every physics step the
/// tracker gets Simulator::sensors() and its JointCommand goes to Simulator::SetCommand(). The
/// runner itself reads the ground truth for the metrics (success, falls, landing errors,
/// tracking, torque saturation, slip, friction use, estimator error, speed) and the 100 Hz log;
/// none of it reaches the controller.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <spot_control/joint_trajectory.h>
#include <spot_control/tracker.h>

#include "spot_sim/simulator.h"

namespace spot_sim {

using spot_control::JointTrajectory;
using spot_control::Leg;
using spot_control::PlannedFoothold;
using spot_control::TrajectorySample;

struct RunOptions {
  double settle_time = 0.5;        ///< s under PD at the first knot before the trajectory starts
                                   ///< (not logged, not in the metrics)
  double start_clearance = 1e-3;   ///< m, the start pose is lifted by this before settling
  std::optional<Eigen::Isometry3d> start_base;  ///< default: the trajectory's first base pose
  double log_rate = 100.0;         ///< Hz of RunResult::log
  double max_roll_pitch = 0.35;    ///< rad (20 deg): |roll| or |pitch| beyond is a fall
  double max_height_error = 0.15;  ///< m: |base z - planned base z| beyond is a fall (needs the
                                   ///< trajectory's base poses)
  double min_body_height = 0.2;    ///< m: base z below (lowest stone top + this) is a fall
  double landing_delay = 0.1;      ///< s after a planned touchdown when the landing is measured
  double final_foot_tolerance = 0.05;  ///< m, each final foot within this of its planned foothold
  double post_failure_time = 0.3;  ///< s simulated after the first failure, then stop
  bool stop_on_failure = true;
  /// The goal region (terrain "goal"): both front feet must end inside it. Empty: not checked.
  std::vector<Eigen::Vector2d> goal_polygon;
  /// |tau| >= this x effort counts as "at the torque limit" (torque_limit_fraction).
  double torque_limit_ratio = 0.98;
  /// N: feet with a normal force above this enter max_friction_ratio (below, the ratio of two
  /// small numbers is noise).
  double friction_ratio_min_normal = 20.0;
  double progress_interval = 1.0;  ///< s of simulated time between on_progress calls
  std::function<void(double t, double t_end)> on_progress;
};

enum class RunStatus {
  kArrived,  ///< success
  kFell,     ///< left the safe envelope: roll/pitch or height out of bounds, a body or leg
             ///< (not foot) contact with a stone, or anything on the pit floor
  kFailed,   ///< no fall, but the final stance / goal region was not reached
};
[[nodiscard]] const char* ToString(RunStatus s);

struct FootholdResult {
  Leg leg = Leg::kFrontLeft;
  int stance_index = -1;
  double planned_time = 0.0;       ///< touchdown time in the plan (s)
  double measured_time = 0.0;      ///< when it was measured (planned + landing_delay)
  std::optional<double> touchdown_time;  ///< first foot contact after the swing started
  Eigen::Vector3d planned = Eigen::Vector3d::Zero();  ///< contact point
  Eigen::Vector3d actual = Eigen::Vector3d::Zero();   ///< sphere centre - radius e_z
  double error = 0.0;              ///< |actual - planned| (m)
  double error_xy = 0.0;           ///< horizontal part (m)
  int planned_stone = -1;          ///< stone containing the planned point, -1 none
  int stone = -1;                  ///< stone the foot touches at measurement, -1 none
  bool in_contact = false;
};

struct LogRow {
  double t = 0.0;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< true
  Eigen::Vector3d base_velocity = Eigen::Vector3d::Zero();  ///< true, world
  Eigen::Isometry3d base_estimate = Eigen::Isometry3d::Identity();  ///< the controller's estimate
  Eigen::Vector3d base_velocity_estimate = Eigen::Vector3d::Zero();
  Vector12d q = Vector12d::Zero();      ///< true joint positions
  Vector12d q_cmd = Vector12d::Zero();  ///< commanded (the servo's current target)
  std::array<bool, kNumLegs> contact_switch{};  ///< what the robot's switches read
  Vector12d tau = Vector12d::Zero();  ///< applied joint torques (N m, after the effort clamp)
  std::array<bool, kNumLegs> contact{};
  std::array<Eigen::Vector3d, kNumLegs> feet{};  ///< foot contact points (sphere centre - r e_z)
  std::array<Eigen::Vector3d, kNumLegs> foot_force{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                  Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< contact force on each foot (N), world
  /// The reference at t (the trajectory's sample: what the replay shows as a ghost): base pose
  /// (empty if the trajectory has none) and joint positions.
  std::optional<Eigen::Isometry3d> base_ref;
  Vector12d q_ref = Vector12d::Zero();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< true whole-body CoM, world
};

struct RunResult {
  RunStatus status = RunStatus::kFailed;
  [[nodiscard]] bool is_success() const { return status == RunStatus::kArrived; }
  std::optional<double> fall_time;     ///< trajectory time of the fall (kFell), s
  std::optional<double> failure_time;  ///< trajectory time of the first failure of any kind
  std::string failure_reason;          ///< empty on success
  bool final_stance_reached = false;
  bool goal_reached = false;           ///< front feet in goal_polygon (true if none given)
  std::array<Eigen::Vector3d, kNumLegs> final_feet{};  ///< measured contact points at the end
  std::vector<FootholdResult> footholds;  ///< one per planned foothold that was reached in time
  double max_landing_error = 0.0;      ///< m over footholds
  double max_tracking_error = 0.0;     ///< rad, max over time and joints of |q*(t) - q(t)|
  int max_tracking_joint = -1;
  Vector12d max_tracking_error_per_joint = Vector12d::Zero();
  double max_roll_pitch = 0.0;         ///< rad, seen during the run
  double max_height_error = 0.0;       ///< m, |z - z*| seen (0 without planned base poses)
  double max_torque_ratio = 0.0;       ///< max |tau| / effort limit
  /// Fraction of the run's physics steps (settling excluded) in which some joint was at
  /// >= torque_limit_ratio x its effort limit.
  double torque_limit_fraction = 0.0;
  /// Max over steps and feet (|force| > friction_ratio_min_normal) of |f_t| / f_n per contact
  /// point, in the point's contact frame (RobotState::foot_friction_ratio). At most the
  /// simulator's mu with the cone; up to sqrt(2) mu with the box.
  double max_friction_ratio = 0.0;
  /// s (foot-steps: two feet at once count twice) of feet whose world force leans more than mu
  /// from vertical: on a stone's edge or side, where the normal is not vertical.
  double edge_contact_time = 0.0;
  /// Per stance (contact to lift-off, or to the end): the horizontal slip of the foot, |integral
  /// of the contact point's material velocity| (the sphere centre's velocity minus its rolling,
  /// w_lower_leg x r e_z). Median and max over stances.
  std::vector<double> stance_slips;
  double median_slip = 0.0, max_slip = 0.0;
  double time_two_or_fewer_feet = 0.0;  ///< s of the run with <= 2 feet in contact (true contact)
  /// The controller's base estimate against the truth, over the run (settling included).
  double estimator_max_position_error = 0.0;    ///< m
  double estimator_rms_position_error = 0.0;    ///< m
  double estimator_final_position_error = 0.0;  ///< m (drift at the end)
  double estimator_max_orientation_error = 0.0; ///< rad
  double estimator_max_velocity_error = 0.0;    ///< m/s
  double estimator_rms_velocity_error = 0.0;    ///< m/s
  bool estimator_measured = true;  ///< false: the controller gave no estimate (metrics are 0)
  /// m/s: true base displacement along x (the walking direction of every terrain here) from
  /// the start of the trajectory to the end of the run, over that time.
  double forward_speed = 0.0;
  std::optional<double> self_collision_time;  ///< first contact between two legs (trajectory time)
  std::string self_collision_links;
  double sim_time = 0.0;               ///< s simulated (settle + run)
  double wall_time = 0.0;              ///< s
  double cpu_time = 0.0;               ///< s of this thread's CPU
  double real_time_factor = 0.0;       ///< sim_time / wall_time (wall clock)
  double real_time_factor_cpu = 0.0;   ///< sim_time / cpu_time (one core's CPU time)
  long steps = 0;
  /// The controller's centroidal MPC (TrackerOptions::mpc; in-process tracker only): solves,
  /// solves that hit the QP's iteration limit, failures (the reference's forces used), and the
  /// per-solve wall time (s) median, p99, max. Zero without the MPC.
  int mpc_solves = 0, mpc_inaccurate = 0, mpc_failures = 0;
  double mpc_solve_time_median = 0.0, mpc_solve_time_p99 = 0.0, mpc_solve_time_max = 0.0;
  std::vector<LogRow> log;
};

/// What a controller returns for one sensor sample: the command to send now and, when the
/// controller can tell it, its base estimate (for the estimator metrics and the log only).
struct ControllerOutput {
  spot_control::JointCommand command;
  std::optional<spot_control::BaseEstimate> estimate;  ///< empty: estimator metrics not measured
};
/// A controller outside the runner (another process, e.g. spot_bridge's controller node): it is
/// called once per physics step with the robot's sensors and the reference time (t_ref, hold as
/// TrajectoryTracker::update) and fills `out`. It may throw; the exception leaves RunTrajectory.
using Controller = std::function<void(const spot_control::SensorData& sensors, double t_ref,
                                      bool hold, ControllerOutput& out)>;

/// Places the robot at the trajectory's first knot (lifted by start_clearance), starts the
/// tracker there (its estimator at that placement), settles it, then tracks the trajectory to
/// its end (or post_failure_time after a failure).
/// @throws std::invalid_argument if the trajectory or an option is invalid or no start base
///   pose is known.
[[nodiscard]] RunResult RunTrajectory(Simulator& sim, const JointTrajectory& trajectory,
                                      const RunOptions& options = {},
                                      const spot_control::TrackerOptions& tracker = {});

/// The same loop with a controller given as a callback (the in-process overload above is this
/// with a TrajectoryTracker). The controller is NOT reset by the runner: it starts wherever it
/// is; the first call is the first settling step. Runs where the controller gives no estimate
/// report the estimator metrics as 0 and estimator_measured = false.
[[nodiscard]] RunResult RunTrajectory(Simulator& sim, const JointTrajectory& trajectory,
                                      const RunOptions& options, const Controller& controller);

}  // namespace spot_sim

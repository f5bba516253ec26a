#pragma once
/// @file
/// Runs a JointTrajectory on the Simulator under PD control and measures the run: success,
/// time of fall, per-foothold landing error, joint tracking error, real-time factor; logs the
/// state at 100 Hz.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "spot_sim/joint_trajectory.h"
#include "spot_sim/simulator.h"

namespace spot_sim {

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
  /// Body-posture feedback (needs the trajectory's base poses), applied to the joint references
  /// at every control update: stance legs get the IK of their reference feet (world) from the
  /// planned body pose moved by posture_gain x the filtered measured pose error (beyond the
  /// plan), so the body is pulled back toward its planned world pose through the legs; swing legs
  /// get the IK of their reference foot from the measured body pose, so the foot lands on its
  /// planned world foothold even when the body is off.
  bool posture_feedback = true;
  double posture_gain = 0.5;         ///< stance overshoot per unit of body pose error
  bool posture_swing = true;         ///< swing legs from the measured body pose (see above)
  double posture_filter_time = 0.02; ///< s, first-order low-pass of the measured pose error
  /// s: after the reference switches a leg between swing and stance, its foot target (body
  /// frame) moves by min-jerk from the old rule's to the new one's over this time; a landing
  /// leg starts from the body pose measured at touchdown, held (PostureFeedback). Without it
  /// the landing leg's target jumped by the body error (1-2 cm, 0.05 rad of roll after a swing,
  /// measured): the leg kicked its corner up at the 45 N m hip_y limit and the body rolled over
  /// the opposite legs (field benchmark 18/30 -> 30/30 with 0.4 s). 0: switch at once.
  double posture_blend_time = 0.4;
  double progress_interval = 1.0;  ///< s of simulated time between on_progress calls
  std::function<void(double t, double t_end)> on_progress;
};

enum class RunStatus {
  kArrived,  ///< success
  kFell,     ///< left the safe envelope: roll/pitch or height out of bounds, a body or leg
             ///< (not foot) contact with a stone, or anything on the pit floor
  kFailed,   ///< no fall, but the final stance / goal region was not reached
};
[[nodiscard]] const char* toString(RunStatus s);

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
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  Vector12d q = Vector12d::Zero();
  Vector12d tau = Vector12d::Zero();  ///< applied joint torques (N m, after the effort clamp)
  std::array<bool, kNumLegs> contact{};
  std::array<Eigen::Vector3d, kNumLegs> feet{};  ///< foot contact points (sphere centre - r e_z)
  std::array<Eigen::Vector3d, kNumLegs> foot_force{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                  Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< contact force on each foot (N), world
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
  double sim_time = 0.0;               ///< s simulated (settle + run)
  double wall_time = 0.0;              ///< s
  double real_time_factor = 0.0;       ///< sim_time / wall_time
  long steps = 0;
  std::vector<LogRow> log;
};

/// Places the robot at the trajectory's first knot (lifted by start_clearance), settles it,
/// then tracks the trajectory to its end (or post_failure_time after a failure).
/// @throws std::invalid_argument if the trajectory is invalid or no start base pose is known.
[[nodiscard]] RunResult runTrajectory(Simulator& sim, const JointTrajectory& trajectory,
                                      const RunOptions& options = {});

/// tau_ff = gravity compensation - sum_i J_i^T f_i (joint rows), at (base, q) with the forces ON
/// the feet (world). Without forces: the legs' gravity compensation only.
[[nodiscard]] Vector12d feedforwardTorque(const spot_kinematics::Model& model,
                                          const Eigen::Isometry3d& base, const Vector12d& q,
                                          const std::array<Eigen::Vector3d, 4>* forces,
                                          double gravity);

}  // namespace spot_sim

#pragma once
/// @file
/// Body-posture feedback on the joint references (RunOptions::posture_*), applied by
/// runTrajectory() at every control update.
///
/// Stance legs: joint targets of their reference feet (world) from a commanded body pose, the
/// planned one moved by posture_gain x the low-passed measured error in x, y and yaw (beyond
/// the plan), so the legs' compliance settles nearer to the planned pose. Swing legs: from the
/// measured body pose (posture_swing), so the foot lands on its planned world foothold even when
/// the body is off. Height and tilt are not corrected: an overshoot there lifted just-landed
/// feet (measured), and the stance legs' PD holds them.
///
/// When the reference switches a leg between swing and stance, the leg's foot target in the
/// body frame moves from the old rule's to the new rule's by min-jerk over posture_blend_time.
/// A landing leg's old rule is the body pose measured at the switch, held: following the
/// measured pose at every update, the leg would not resist the body's roll (its foot lifted with
/// the body, measured); switching at once, the target jumped by the body error.

#include <array>

#include <Eigen/Geometry>
#include <spot_kinematics/data.h>
#include <spot_kinematics/model.h>

#include "spot_sim/joint_trajectory.h"
#include "spot_sim/runner.h"

namespace spot_sim {

class PostureFeedback {
 public:
  /// update_period: s between apply() calls (the error filter's step).
  PostureFeedback(const spot_kinematics::Model& model, const RunOptions& options,
                  double update_period);

  /// Replaces sample.q, leg by leg where the IK succeeds, for the reference time t_ref and the
  /// measured base pose. No-op without sample.base or with options.posture_feedback off.
  /// Legs without sample.in_contact are stance legs.
  void apply(double t_ref, const Eigen::Isometry3d& measured_base, TrajectorySample& sample);

 private:
  const spot_kinematics::Model& model_;
  RunOptions options_;
  double filter_alpha_;
  spot_kinematics::Data data_;
  Eigen::Vector3d err_p_ = Eigen::Vector3d::Zero();  // filtered position error (world, x y)
  double err_yaw_ = 0.0;                               // filtered yaw error
  std::array<bool, kNumLegs> stance_{true, true, true, true};  // last reference contact flags
  std::array<double, kNumLegs> switch_time_{};                  // when each flag last changed
  std::array<Eigen::Isometry3d, kNumLegs> touchdown_inv_{};     // measured pose^-1 at landing
};

}  // namespace spot_sim

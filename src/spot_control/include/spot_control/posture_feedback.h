#pragma once
/// @file
/// Body-posture feedback on the joint references (PostureOptions), applied by the tracker
/// (tracker.h) at every reference update, on the ESTIMATED body pose (state_estimator.h).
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

#include "spot_control/joint_trajectory.h"

namespace spot_control {

using spot_kinematics::kNumLegs;

struct PostureOptions {
  /// Body-posture feedback (needs the trajectory's base poses), applied to the joint references
  /// at every control update: stance legs get the IK of their reference feet (world) from the
  /// planned body pose moved by gain x the filtered pose error (estimated vs planned), so the
  /// body is pulled back toward its planned world pose through the legs; swing legs get the IK
  /// of their reference foot from the estimated body pose, so the foot lands on its planned
  /// world foothold even when the body is off.
  bool enabled = true;
  double gain = 0.5;          ///< stance overshoot per unit of body pose error
  bool swing = true;          ///< swing legs from the estimated body pose (see above)
  double filter_time = 0.02;  ///< s, first-order low-pass of the pose error
  /// s: after the reference switches a leg between swing and stance, its foot target (body
  /// frame) moves by min-jerk from the old rule's to the new one's over this time; a landing
  /// leg starts from the body pose estimated at touchdown, held. Without it the landing leg's
  /// target jumped by the body error (1-2 cm, 0.05 rad of roll after a swing, measured): the leg
  /// kicked its corner up at the 45 N m hip_y limit and the body rolled over the opposite legs
  /// (field benchmark 18/30 -> 30/30 with 0.4 s). 0: switch at once.
  double blend_time = 0.4;
};

class PostureFeedback {
 public:
  /// update_period: s between apply() calls (the error filter's step).
  PostureFeedback(const spot_kinematics::Model& model, const PostureOptions& options,
                  double update_period);

  /// Replaces sample.q, leg by leg where the IK succeeds, for the reference time t_ref and the
  /// measured base pose. No-op without sample.base or with options.enabled off.
  /// Legs without sample.in_contact are stance legs.
  void apply(double t_ref, const Eigen::Isometry3d& measured_base, TrajectorySample& sample);

  /// Forgets the filtered error and the swing/stance history (as constructed).
  void reset();

 private:
  const spot_kinematics::Model& model_;
  PostureOptions options_;
  double filter_alpha_;
  spot_kinematics::Data data_;
  Eigen::Vector3d err_p_ = Eigen::Vector3d::Zero();  // filtered position error (world, x y)
  double err_yaw_ = 0.0;                               // filtered yaw error
  std::array<bool, kNumLegs> stance_{true, true, true, true};  // last reference contact flags
  std::array<double, kNumLegs> switch_time_{};                  // when each flag last changed
  std::array<Eigen::Isometry3d, kNumLegs> touchdown_inv_{};     // measured pose^-1 at landing
};

}  // namespace spot_control

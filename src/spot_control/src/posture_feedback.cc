#include "spot_control/posture_feedback.h"

#include <algorithm>
#include <limits>

#include <spot_kinematics/inverse_kinematics.h>
#include <spot_kinematics/kinematics.h>

#include "spot_control/gait_trajectory.h"  // MinJerk

namespace spot_control {

PostureFeedback::PostureFeedback(const spot_kinematics::Model& model, const PostureOptions& options,
                                 double update_period)
    : model_(model),
      options_(options),
      filter_alpha_(std::clamp(update_period / options.filter_time, 0.0, 1.0)),
      data_(model) {
  reset();
}

void PostureFeedback::reset() {
  err_p_.setZero();
  err_yaw_ = 0.0;
  stance_.fill(true);
  switch_time_.fill(-std::numeric_limits<double>::infinity());
  touchdown_inv_.fill(Eigen::Isometry3d::Identity());
}

void PostureFeedback::apply(double t_ref, const Eigen::Isometry3d& measured_base,
                            TrajectorySample& s) {
  if (!options_.enabled || !s.base) return;
  const Eigen::Isometry3d& planned = *s.base;
  const Eigen::Vector3d ep = planned.translation() - measured_base.translation();
  const Eigen::AngleAxisd ea(planned.linear() * measured_base.linear().transpose());
  err_p_ += filter_alpha_ * (Eigen::Vector3d(ep.x(), ep.y(), 0.0) - err_p_);
  err_yaw_ += filter_alpha_ * ((ea.angle() * ea.axis()).z() - err_yaw_);
  Eigen::Isometry3d cmd = planned;
  cmd.translation() += options_.gain * err_p_;
  cmd.linear() = Eigen::AngleAxisd(options_.gain * err_yaw_, Eigen::Vector3d::UnitZ())
                     .toRotationMatrix() *
                 planned.linear();
  const Eigen::Isometry3d cmd_inv = cmd.inverse();
  const Eigen::Isometry3d swing_inv =
      options_.swing ? measured_base.inverse() : planned.inverse();
  const auto& feet = spot_kinematics::FootPositions(model_, data_, planned, s.q);
  for (int l = 0; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    const bool stance = !s.in_contact || (*s.in_contact)[L];
    if (stance != stance_[L]) {
      stance_[L] = stance;
      switch_time_[L] = t_ref;
      if (stance) touchdown_inv_[L] = swing_inv;
    }
    const double b = options_.blend_time > 0
                         ? MinJerk((t_ref - switch_time_[L]) / options_.blend_time)
                         : 1.0;
    const Eigen::Vector3d in_new = (stance ? cmd_inv : swing_inv) * feet[L];
    Eigen::Vector3d target = in_new;
    if (b < 1.0) {
      const Eigen::Vector3d in_old = (stance ? touchdown_inv_[L] : cmd_inv) * feet[L];
      target = (1.0 - b) * in_old + b * in_new;
    }
    const auto r = spot_kinematics::LegInverseKinematics(model_, spot_kinematics::kAllLegs[L], target);
    if (r.is_success()) s.q.segment<3>(3 * l) = r.q;
  }
}

}  // namespace spot_control

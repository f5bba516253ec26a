#include "spot_kinematics/body_pose.h"

#include <cmath>

namespace spot_kinematics {

Eigen::Isometry3d BodyPose::transform() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = xyz;
  return t;
}

BodyPose BodyPoseFromFootholds(const std::array<Eigen::Vector3d, kNumLegs>& f,
                               const BodyPoseOptions& options) {
  const auto FL = LegIndex(Leg::kFrontLeft), FR = LegIndex(Leg::kFrontRight);
  const auto RL = LegIndex(Leg::kRearLeft), RR = LegIndex(Leg::kRearRight);
  BodyPose pose;
  pose.xyz = (f[FL] + f[FR] + f[RL] + f[RR]) / 4.0;
  pose.xyz.z() += options.height;
  const Eigen::Vector2d fwd = ((f[FL] + f[FR]) - (f[RL] + f[RR])).head<2>();
  const Eigen::Vector2d lat = ((f[FL] + f[RL]) - (f[FR] + f[RR])).head<2>();
  // The forward vector is the sum of the two side vectors (FL - RL) + (FR - RR); it is robust to
  // one foot being ahead of its partner, unlike the lateral vector, which is only the fallback.
  Eigen::Vector2d dir = fwd;
  if (dir.norm() < 1e-9) dir = Eigen::Vector2d(lat.y(), -lat.x());
  pose.yaw = dir.norm() > 1e-9 ? std::atan2(dir.y(), dir.x()) : 0.0;
  return pose;
}

}  // namespace spot_kinematics

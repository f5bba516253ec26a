#pragma once
/// @file
/// Body pose from four footholds (paper sec. IV-B, plus yaw).

#include <array>

#include "spot_kinematics/model.h"

namespace spot_kinematics {

struct BodyPoseOptions {
  double height = 0.45;  ///< base origin height above the mean foothold height (m), paper IV-B
};

struct BodyPose {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();  ///< base origin in world
  double yaw = 0.0;                               ///< rad, roll = pitch = 0
  [[nodiscard]] Eigen::Isometry3d transform() const;
};

/// x-y at the mean of the four footholds (ground contact points, order FL, FR, RL, RR), z at
/// mean foothold z + height, yaw from the feet's arrangement: the direction of (front mid - rear
/// mid) = ((FL - RL) + (FR - RR)) / 2, so the body turns with the path; if that vanishes, the
/// (left mid - right mid) vector rotated by -90 deg; if both vanish, yaw 0.
[[nodiscard]] BodyPose BodyPoseFromFootholds(const std::array<Eigen::Vector3d, kNumLegs>& footholds,
                                             const BodyPoseOptions& options = {});

}  // namespace spot_kinematics

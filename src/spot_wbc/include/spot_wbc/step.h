#pragma once
/// @file
/// One step of the gait: the stance before, the stance after, which foot swings.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "spot_kinematics/body_pose.h"
#include "spot_kinematics/model.h"

namespace spot_wbc {

using spot_kinematics::kNumLegs;
using spot_kinematics::Leg;

/// A stance: contact points (stone surface), body pose and its IK joint configuration.
struct StanceState {
  std::array<Eigen::Vector3d, kNumLegs> feet;  ///< contact points FL, FR, RL, RR
  spot_kinematics::BodyPose body;              ///< base pose (roll = pitch = 0)
  spot_kinematics::Vector12d q = spot_kinematics::Vector12d::Zero();
  /// Optional support body pose (spot_gait's "support") used only for the initial guess.
  std::optional<spot_kinematics::BodyPose> support_body;
};

/// The step from `start` to `end`: feet other than `swing` are the same in both.
struct StepSpec {
  StanceState start;
  StanceState end;
  Leg swing = Leg::kFrontLeft;
};

}  // namespace spot_wbc

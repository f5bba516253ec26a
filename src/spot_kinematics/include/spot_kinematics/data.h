#pragma once
/// @file
/// Workspace and outputs of the kinematics algorithms (Pinocchio-style Data).

#include <array>
#include <vector>

#include "spot_kinematics/model.h"

namespace spot_kinematics {

/// Preallocated per-model workspace; every algorithm writes into it without allocating.
struct Data {
  explicit Data(const Model& model);

  // ForwardKinematics()
  std::vector<Eigen::Isometry3d> body_pose;   ///< world pose of each body frame
  std::vector<Eigen::Vector3d> axis_world;    ///< joint axis of each body in world (base: 0)
  std::vector<Eigen::Vector3d> com_world;     ///< each body's CoM in world
  std::array<Eigen::Vector3d, kNumLegs> foot_position;  ///< foot sphere centres in world
  // ComputeFootJacobians()
  std::array<Matrix3x18d, kNumLegs> foot_jacobian;      ///< d foot_position / d v
  // CenterOfMass(), ComputeComJacobian()
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< whole-body CoM in world
  Matrix3x18d com_jacobian = Matrix3x18d::Zero();       ///< d com / d v
  // ComputeCentroidalMap(), ComputeCentroidalMomentum()
  Matrix6x18d centroidal_map = Matrix6x18d::Zero();     ///< A_G: h_G = A_G v
  Eigen::Matrix<double, 6, 1> centroidal_momentum = Eigen::Matrix<double, 6, 1>::Zero();
  ///< h_G = [linear momentum; angular momentum about the CoM], world frame
};

}  // namespace spot_kinematics

#pragma once
/// @file
/// Forward kinematics, foot Jacobians, centre of mass and centroidal momentum.
///
/// Configuration: base pose (world_T_body, an Eigen::Isometry3d) and q (dim model.nq() = 12).
/// Velocity v (dim model.nv() = 18): [base-origin linear velocity in world; base angular velocity
/// in world; q dot]. The base pose integrates as p += dt v[0:3], R = exp(dt [v[3:6]]x) R.
/// All Jacobians are analytic and expressed in the world frame.
///
/// Sizes are checked: a wrong size throws std::invalid_argument "... expected N, got M".

#include <Eigen/Core>

#include "spot_kinematics/data.h"
#include "spot_kinematics/model.h"

namespace spot_kinematics {

/// World pose of every body and foot: fills data.body_pose, data.axis_world, data.com_world,
/// data.foot_position. @param q joint angles (dim model.nq()).
void ForwardKinematics(const Model& model, Data& data, const Eigen::Isometry3d& base,
                       const Eigen::Ref<const Eigen::VectorXd>& q);

/// Foot sphere centres in world (runs ForwardKinematics). @returns data.foot_position.
const std::array<Eigen::Vector3d, kNumLegs>& FootPositions(
    const Model& model, Data& data, const Eigen::Isometry3d& base,
    const Eigen::Ref<const Eigen::VectorXd>& q);

/// Foot position Jacobians (3 x nv each). @pre ForwardKinematics() ran. @returns data.foot_jacobian.
const std::array<Matrix3x18d, kNumLegs>& ComputeFootJacobians(const Model& model, Data& data);

/// Whole-body CoM from the last ForwardKinematics(). @returns data.com.
const Eigen::Vector3d& CenterOfMass(const Model& model, Data& data);
/// CoM after running ForwardKinematics(base, q). @returns data.com.
const Eigen::Vector3d& CenterOfMass(const Model& model, Data& data, const Eigen::Isometry3d& base,
                                    const Eigen::Ref<const Eigen::VectorXd>& q);

/// CoM Jacobian (3 x nv). @pre ForwardKinematics() ran. @returns data.com_jacobian (also data.com).
const Matrix3x18d& ComputeComJacobian(const Model& model, Data& data);

/// Centroidal momentum matrix A_G (6 x nv): [linear; angular about the CoM] = A_G v.
/// @pre ForwardKinematics() ran. @returns data.centroidal_map (also fills data.com).
const Matrix6x18d& ComputeCentroidalMap(const Model& model, Data& data);

/// h_G = A_G v. @pre ForwardKinematics() ran. @param v dim model.nv().
/// @returns data.centroidal_momentum (also fills data.centroidal_map and data.com).
const Eigen::Matrix<double, 6, 1>& ComputeCentroidalMomentum(
    const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v);

/// Everything above except the momentum: FK, foot Jacobians, CoM, CoM Jacobian.
void ComputeKinematics(const Model& model, Data& data, const Eigen::Isometry3d& base,
                       const Eigen::Ref<const Eigen::VectorXd>& q);

/// Base pose integration used by the velocity convention above (for finite differences).
[[nodiscard]] Eigen::Isometry3d IntegrateBase(const Eigen::Isometry3d& base,
                                              const Eigen::Ref<const Eigen::VectorXd>& v,
                                              double dt);

}  // namespace spot_kinematics

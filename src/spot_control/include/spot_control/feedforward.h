#pragma once
/// @file
/// Feed-forward joint torques of the tracker: the legs' gravity compensation minus J^T f of the
/// reference's contact forces.

#include <array>

#include <Eigen/Geometry>
#include <spot_kinematics/model.h>

namespace spot_control {

/// tau_ff = gravity compensation - sum_i J_i^T f_i (joint rows), at (base, q) with the forces ON
/// the feet (world). Without forces: the legs' gravity compensation only. Only the base's
/// orientation matters (the joint columns of the Jacobians do not depend on its position).
[[nodiscard]] spot_kinematics::Vector12d FeedforwardTorque(
    const spot_kinematics::Model& model, const Eigen::Isometry3d& base,
    const spot_kinematics::Vector12d& q, const std::array<Eigen::Vector3d, 4>* forces,
    double gravity);

}  // namespace spot_control

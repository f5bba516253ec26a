#pragma once
/// @file
/// What a controller exchanges with the robot, in the shape of Spot's low-level joint API: per
/// joint a position, velocity and feed-forward torque with per-joint gains (the servo computes
/// tau = kp (q* - q) + kd (v* - v) + tau_ff, clamped to the joint's torque limit), and what the
/// robot's own sensors give back: joint encoders, an IMU on the body, a contact switch per foot.
///
/// SensorData is the controller's ONLY input from the robot. It has no world pose, no base
/// velocity, no contact forces, no stone indices: nothing a real robot cannot measure on
/// itself. spot_control's tests enforce the field list (sensor_data_test.cc), so adding a
/// field is a reviewed change.

#include <array>

#include <Eigen/Core>
#include <spot_kinematics/model.h>

namespace spot_control {

using spot_kinematics::kNumJoints;
using spot_kinematics::kNumLegs;
using spot_kinematics::Vector12d;

/// The joint servo's command, held until the next one (spot_kinematics q order).
struct JointCommand {
  Vector12d q = Vector12d::Zero();       ///< rad, position target
  Vector12d v = Vector12d::Zero();       ///< rad/s, velocity target
  Vector12d tau_ff = Vector12d::Zero();  ///< N m, feed-forward torque
  Vector12d kp = Vector12d::Zero();      ///< N m / rad, per-joint stiffness (>= 0)
  Vector12d kd = Vector12d::Zero();      ///< N m s / rad, per-joint damping (>= 0)
};

/// The IMU on the body, at the body frame's origin, axes along the body frame.
struct ImuReading {
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< rad/s, gyro, body frame
  /// m/s^2, accelerometer: specific force R^T (a - g_vec), body frame (at rest: +9.81 along
  /// the body's up axis).
  Eigen::Vector3d linear_acceleration = Eigen::Vector3d::Zero();
};

/// One sample of the robot's sensors.
struct SensorData {
  double time = 0.0;                   ///< s, the robot's clock
  Vector12d q = Vector12d::Zero();     ///< rad, joint encoders
  Vector12d v = Vector12d::Zero();     ///< rad/s, joint velocities (encoder differentiation)
  Vector12d tau = Vector12d::Zero();   ///< N m, joint torques the servo applied (motor current)
  ImuReading imu;
  std::array<bool, kNumLegs> foot_contact{};  ///< foot contact switches (FL, FR, RL, RR)
};

}  // namespace spot_control

#pragma once
/// @file
/// The base state from the robot's own sensors (SensorData): IMU + leg kinematics + foot
/// contacts, in the style of the MIT Cheetah 3 estimator (Bledt et al., IROS 2018):
///
/// - Orientation: the gyro integrated on SO(3), roll and pitch pulled toward the
///   accelerometer's gravity direction by a complementary filter (time constant
///   tilt_correction_time, only while | |f - a| - g | < accel_gate, a the filter's own
///   low-passed acceleration). Yaw is the gyro's integral:
///   it drifts with the gyro's bias (nothing measures it).
/// - Position and velocity: a linear Kalman filter over x = [p, v, c_FL, c_FR, c_RL, c_RR]
///   (18 states, world frame; p the body origin, c_i the foot sphere centres).
///   Predict: p += v dt + a dt^2 / 2, v += a dt with a = R f_imu + g_vec; a stance foot's
///   centre moves as its sphere rolls (w_lower_leg x r e_z, no slip), a swing foot's is free
///   (large process noise). Update per foot: c_i - p = R r_i(q) (forward kinematics) and, for a
///   stance foot, v = w_ll x r e_z - w x R r_i - R J_i(q) qdot (the contact point at rest).
///   A foot is in stance while its contact switch says so (and, if a schedule is given, the
///   schedule agrees).
/// Nothing absolute is measured in x, y and yaw: they drift with the slips and the noise, as on
/// a robot without vision.

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <spot_kinematics/data.h>
#include <spot_kinematics/model.h>

#include "spot_control/robot_interface.h"

namespace spot_control {

struct EstimatorOptions {
  double gravity = 9.81;               ///< m/s^2
  double tilt_correction_time = 1.0;   ///< s, complementary filter time constant for roll/pitch
  double accel_gate = 1.5;             ///< m/s^2, tilt correction only while | |f| - g | < this
  /// s: low-pass of the filter's own acceleration (d v / dt), removed from the accelerometer's
  /// reading before it is taken for gravity.
  double acceleration_filter_time = 0.05;
  double accel_noise = 0.5;            ///< m/s^2 per sqrt(Hz): process noise of v
  double position_noise = 1e-3;        ///< m per sqrt(s): process noise of p
  double stance_foot_noise = 2e-3;     ///< m per sqrt(s): process noise of a stance foot
  double swing_foot_noise = 10.0;      ///< m per sqrt(s): process noise of a swing foot
  double kinematic_noise = 3e-3;       ///< m, std of the foot position measurement
  double velocity_noise = 0.05;        ///< m/s, std of the stance-leg velocity measurement
  double initial_position_std = 1e-3;  ///< m
  double initial_velocity_std = 1e-2;  ///< m/s
};

/// The estimate (world frame).
struct BaseEstimate {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< body frame in world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();   ///< of the body origin
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  ///< world frame
  std::array<Eigen::Vector3d, kNumLegs> feet{};  ///< estimated foot sphere centres
  std::array<bool, kNumLegs> stance{};           ///< feet used as stance in the last update
};

class StateEstimator {
 public:
  /// @throws std::invalid_argument if an option is not positive (gravity, noises, times).
  StateEstimator(const spot_kinematics::Model& model, const EstimatorOptions& options = {});

  /// Starts at a known pose (where the robot was placed: its start pose in the plan), at rest,
  /// the feet from forward kinematics of q.
  void reset(const Eigen::Isometry3d& base, const Vector12d& q);

  /// One sensor sample; dt is the difference of sensors.time to the previous sample's (the first
  /// sample after reset() predicts nothing, it only corrects). `schedule`, if given, is the
  /// planned contact of each foot: a foot is in stance only where the switch and the schedule
  /// agree.
  void update(const SensorData& sensors, const std::array<bool, kNumLegs>* schedule = nullptr);

  [[nodiscard]] const BaseEstimate& estimate() const { return estimate_; }
  [[nodiscard]] const EstimatorOptions& options() const { return options_; }

 private:
  const spot_kinematics::Model& model_;
  EstimatorOptions options_;
  spot_kinematics::Data data_;
  Eigen::Quaterniond orientation_ = Eigen::Quaterniond::Identity();
  Eigen::Matrix<double, 18, 1> x_ = Eigen::Matrix<double, 18, 1>::Zero();
  Eigen::Matrix<double, 18, 18> P_ = Eigen::Matrix<double, 18, 18>::Identity();
  double last_time_ = 0.0;
  Eigen::Vector3d accel_lp_ = Eigen::Vector3d::Zero();      // world, low-passed d v / dt
  Eigen::Vector3d prev_velocity_ = Eigen::Vector3d::Zero();
  bool started_ = false;
  BaseEstimate estimate_;
};

}  // namespace spot_control

// The base state estimator on synthetic sensor data generated from exact kinematics: the body
// moves while the four feet roll without slipping on the ground; IMU = the exact body motion.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/inverse_kinematics.h>
#include <spot_kinematics/kinematics.h>

#include "spot_control/state_estimator.h"
#include "test_util.h"

namespace spot_control {
namespace {

using test::model;

constexpr double kDt = 0.002;

/// Joints that put the four sphere centres at `feet` (world) from `base`.
Vector12d IkAll(const Eigen::Isometry3d& base, const std::array<Eigen::Vector3d, 4>& feet) {
  Vector12d q;
  for (int l = 0; l < 4; ++l) {
    const auto r = spot_kinematics::LegInverseKinematics(
        model(), spot_kinematics::kAllLegs[static_cast<std::size_t>(l)], base.inverse() * feet[static_cast<std::size_t>(l)]);
    EXPECT_TRUE(r.is_success());
    q.segment<3>(3 * l) = r.q;
  }
  return q;
}

/// A 0.1 m forward min-jerk shift of the body over 1 s (then 0.5 s at rest) with the feet rolling
/// on flat ground: the estimator must follow it from the sensors alone.
struct Motion {
  Eigen::Isometry3d base0 = Eigen::Isometry3d::Identity();
  std::array<Eigen::Vector3d, 4> feet0{};
  Motion() {
    base0.translation() = Eigen::Vector3d(0.0, 0.0, 0.46);
    Vector12d q0;
    for (int l = 0; l < 4; ++l) q0.segment<3>(3 * l) << 0.0, 1.04, -1.8;
    spot_kinematics::Data d(model());
    feet0 = spot_kinematics::FootPositions(model(), d, base0, q0);
  }
  [[nodiscard]] static double x(double t) {
    const double u = std::clamp(t, 0.0, 1.0);
    return 0.1 * (10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5));
  }
  [[nodiscard]] static double xdd(double t) {
    const double u = std::clamp(t, 0.0, 1.0);
    return t > 1.0 ? 0.0 : 0.1 * (60 * u - 180 * u * u + 120 * u * u * u);
  }
  [[nodiscard]] Eigen::Isometry3d base(double t) const {
    Eigen::Isometry3d b = base0;
    b.translation().x() += x(t);
    return b;
  }
  /// The joints at t with the feet rolled: a sphere centre moves by r (dtheta_y, -dtheta_x) when
  /// its lower leg turns (about y: hip_y + knee; about x: hip_x), two fixed-point passes.
  [[nodiscard]] Vector12d q(double t) const {
    const Vector12d q_start = IkAll(base0, feet0);
    std::array<Eigen::Vector3d, 4> feet = feet0;
    Vector12d qt = IkAll(base(t), feet);
    for (int it = 0; it < 3; ++it) {
      for (int l = 0; l < 4; ++l) {
        const double dty = (qt(3 * l + 1) + qt(3 * l + 2)) - (q_start(3 * l + 1) + q_start(3 * l + 2));
        const double dtx = qt(3 * l) - q_start(3 * l);
        feet[static_cast<std::size_t>(l)] = feet0[static_cast<std::size_t>(l)] +
                                            model().foot_radius * Eigen::Vector3d(dty, -dtx, 0.0);
      }
      qt = IkAll(base(t), feet);
    }
    return qt;
  }
  [[nodiscard]] SensorData sensors(double t) const {
    SensorData s;
    s.time = t;
    s.q = q(t);
    s.v = (q(t + 1e-4) - q(t - 1e-4)) / 2e-4;
    s.imu.angular_velocity.setZero();
    s.imu.linear_acceleration = Eigen::Vector3d(xdd(t), 0.0, 9.81);  // R = I
    s.foot_contact = {true, true, true, true};
    return s;
  }
};

TEST(StateEstimator, FollowsABodyShiftOnRollingFeetFromTheSensorsAlone) {
  const Motion m;
  StateEstimator est(model());
  est.reset(m.base0, m.q(0.0));
  double max_err = 0.0, max_verr = 0.0;
  for (double t = 0.0; t <= 1.5; t += kDt) {
    est.update(m.sensors(t));
    const Eigen::Vector3d err = est.estimate().pose.translation() - m.base(t).translation();
    max_err = std::max(max_err, err.norm());
    if (t > 0.05) {
      const double v_true = (Motion::x(t + 1e-4) - Motion::x(t - 1e-4)) / 2e-4;
      max_verr = std::max(max_verr, (est.estimate().linear_velocity - Eigen::Vector3d(v_true, 0, 0)).norm());
    }
  }
  // The kinematics are exact up to the fixed-point rolling (< 0.1 mm): errors are the filter's.
  EXPECT_LT(max_err, 2e-3);
  EXPECT_LT(max_verr, 0.02);  // peak speed 0.19 m/s
  EXPECT_NEAR(est.estimate().pose.translation().x(), m.base(1.5).translation().x(), 1e-3);
  // Roll/pitch: the accelerometer reads the shift's acceleration too (up to 0.58 m/s^2, 0.06 rad
  // if taken for gravity); removing the filter's own acceleration leaves 0.2 mrad (measured).
  EXPECT_LT(Eigen::AngleAxisd(est.estimate().pose.linear()).angle(), 1e-3);
}

TEST(StateEstimator, AccelerometerCorrectsAWrongInitialTilt) {
  const Motion m;
  Eigen::Isometry3d wrong = m.base0;
  wrong.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()).toRotationMatrix();
  StateEstimator est(model());
  est.reset(wrong, m.q(0.0));
  SensorData s = m.sensors(0.0);
  double after_1s = 0.0;
  for (double t = 0.0; t <= 5.0; t += kDt) {
    s.time = t;
    est.update(s);
    if (std::abs(t - 1.0) < kDt / 2) after_1s = Eigen::AngleAxisd(est.estimate().pose.linear()).angle();
  }
  EXPECT_NEAR(after_1s, 0.05 * std::exp(-1.0), 0.003);
  // Time constant 1 s: 0.05 e^-5 = 3.4e-4 rad.
  EXPECT_LT(Eigen::AngleAxisd(est.estimate().pose.linear()).angle(), 1e-3);
}

TEST(StateEstimator, GyroBiasDriftsTheYawAsExpected) {
  const Motion m;
  StateEstimator est(model());
  est.reset(m.base0, m.q(0.0));
  SensorData s = m.sensors(0.0);
  s.imu.angular_velocity = Eigen::Vector3d(0, 0, 1e-3);  // 1 mrad/s of bias, nothing measures yaw
  for (double t = 0.0; t <= 10.0 + 1e-9; t += kDt) {
    s.time = t;
    est.update(s);
  }
  const Eigen::Matrix3d R = est.estimate().pose.linear();
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.01, 2e-4);
  // The position follows the legs: a pure yaw of the estimate moves the body by |r| dyaw at most.
  EXPECT_LT((est.estimate().pose.translation() - m.base0.translation()).norm(), 0.01);
}

TEST(StateEstimator, NoisySensorsAtRestStayNearTheTruth) {
  const Motion m;
  StateEstimator est(model());
  est.reset(m.base0, m.q(0.0));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const SensorData s0 = m.sensors(0.0);
  double max_err = 0.0;
  for (double t = 0.0; t <= 5.0; t += kDt) {
    SensorData s = s0;
    s.time = t;
    for (int j = 0; j < 12; ++j) {
      s.q(j) += 1e-3 * n(rng);
      s.v(j) += 0.05 * n(rng);
    }
    for (int i = 0; i < 3; ++i) {
      s.imu.angular_velocity(i) += 0.01 * n(rng);
      s.imu.linear_acceleration(i) += 0.1 * n(rng);
    }
    est.update(s);
    max_err = std::max(max_err, (est.estimate().pose.translation() - m.base0.translation()).norm());
  }
  EXPECT_LT(max_err, 5e-3);  // 1 mrad of encoder noise is ~0.5 mm at the foot
}

TEST(StateEstimator, RejectsNonPositiveOptions) {
  EstimatorOptions o;
  o.kinematic_noise = 0.0;
  EXPECT_THROW(StateEstimator(model(), o), std::invalid_argument);
}

}  // namespace
}  // namespace spot_control

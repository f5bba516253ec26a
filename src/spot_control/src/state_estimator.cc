#include "spot_control/state_estimator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <spot_kinematics/kinematics.h>

namespace spot_control {

namespace {

Eigen::Quaterniond ExpQuat(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  if (a < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, phi / a));
}

}  // namespace

StateEstimator::StateEstimator(const spot_kinematics::Model& model, const EstimatorOptions& o)
    : model_(model), options_(o), data_(model) {
  const std::pair<const char*, double> positive[] = {
      {"gravity", o.gravity}, {"tilt_correction_time", o.tilt_correction_time},
      {"accel_gate", o.accel_gate}, {"acceleration_filter_time", o.acceleration_filter_time}, {"accel_noise", o.accel_noise},
      {"position_noise", o.position_noise}, {"stance_foot_noise", o.stance_foot_noise},
      {"swing_foot_noise", o.swing_foot_noise}, {"kinematic_noise", o.kinematic_noise},
      {"velocity_noise", o.velocity_noise}, {"initial_position_std", o.initial_position_std},
      {"initial_velocity_std", o.initial_velocity_std}};
  for (const auto& [name, value] : positive) {
    if (!(value > 0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("EstimatorOptions::") + name +
                                  " must be finite and > 0, got " + std::to_string(value));
    }
  }
  reset(Eigen::Isometry3d::Identity(), Vector12d::Zero());
}

void StateEstimator::reset(const Eigen::Isometry3d& base, const Vector12d& q) {
  orientation_ = Eigen::Quaterniond(base.linear()).normalized();
  const auto& feet = spot_kinematics::FootPositions(model_, data_, base, q);
  x_.setZero();
  x_.head<3>() = base.translation();
  for (int l = 0; l < kNumLegs; ++l) x_.segment<3>(6 + 3 * l) = feet[static_cast<std::size_t>(l)];
  P_.setZero();
  P_.block<3, 3>(0, 0).diagonal().setConstant(std::pow(options_.initial_position_std, 2));
  P_.block<3, 3>(3, 3).diagonal().setConstant(std::pow(options_.initial_velocity_std, 2));
  P_.block<12, 12>(6, 6).diagonal().setConstant(std::pow(options_.initial_position_std, 2));
  started_ = false;
  accel_lp_.setZero();
  prev_velocity_.setZero();
  estimate_ = BaseEstimate();
  estimate_.pose = base;
  estimate_.feet = feet;
  estimate_.stance.fill(true);
}

void StateEstimator::update(const SensorData& s, const std::array<bool, kNumLegs>* schedule) {
  const EstimatorOptions& o = options_;
  const double dt = started_ ? s.time - last_time_ : 0.0;
  last_time_ = s.time;
  started_ = true;
  const Eigen::Vector3d w_body = s.imu.angular_velocity;
  const Eigen::Vector3d f_body = s.imu.linear_acceleration;

  // ---- orientation: gyro + accelerometer tilt correction
  if (dt > 0) {
    orientation_ = (orientation_ * ExpQuat(w_body * dt)).normalized();
    // Gravity as the accelerometer sees it: the specific force minus the body's own
    // acceleration (the low-passed derivative of the filter's velocity, which the legs'
    // odometry anchors), so a sustained body shift does not tilt the estimate.
    const Eigen::Vector3d g_body =
        f_body - orientation_.conjugate() * accel_lp_;
    const double fn = g_body.norm();
    if (std::abs(fn - o.gravity) < o.accel_gate && fn > 0) {
      const Eigen::Vector3d m = g_body / fn;                                    // measured up
      const Eigen::Vector3d u = orientation_.conjugate() * Eigen::Vector3d::UnitZ();  // estimated up
      const double k = std::min(1.0, dt / o.tilt_correction_time);
      orientation_ = (orientation_ * ExpQuat(k * m.cross(u))).normalized();
    }
  }
  const Eigen::Matrix3d R = orientation_.toRotationMatrix();
  const Eigen::Vector3d w_world = R * w_body;

  // ---- stance feet
  std::array<bool, kNumLegs> stance{};
  for (int l = 0; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    stance[L] = s.foot_contact[L] && (schedule == nullptr || (*schedule)[L]);
  }

  // Kinematics at the estimated orientation, origin at 0: foot_position = R r_i.
  Eigen::Isometry3d rot = Eigen::Isometry3d::Identity();
  rot.linear() = R;
  spot_kinematics::ComputeKinematics(model_, data_, rot, s.q);
  const Eigen::Vector3d r_ez(0, 0, model_.foot_radius);
  std::array<Eigen::Vector3d, kNumLegs> rel{}, roll_vel{};
  for (int l = 0; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    rel[L] = data_.foot_position[L];
    Eigen::Vector3d w_ll = w_world;
    const auto& bodies = model_.leg(spot_kinematics::kAllLegs[L]).bodies;
    for (int k = 0; k < 3; ++k) {
      const int b = bodies[static_cast<std::size_t>(k)];
      const int j = model_.bodies[static_cast<std::size_t>(b)].q_index;
      w_ll += data_.axis_world[static_cast<std::size_t>(b)] * s.v(j);
    }
    roll_vel[L] = w_ll.cross(r_ez);  // the sphere centre's velocity when it rolls without slip
  }

  // ---- predict
  if (dt > 0) {
    const Eigen::Vector3d a = R * f_body - Eigen::Vector3d(0, 0, o.gravity);
    x_.head<3>() += x_.segment<3>(3) * dt + 0.5 * a * dt * dt;
    x_.segment<3>(3) += a * dt;
    for (int l = 0; l < kNumLegs; ++l) {
      if (stance[static_cast<std::size_t>(l)]) x_.segment<3>(6 + 3 * l) += roll_vel[static_cast<std::size_t>(l)] * dt;
    }
    Eigen::Matrix<double, 18, 18> F = Eigen::Matrix<double, 18, 18>::Identity();
    F.block<3, 3>(0, 3).diagonal().setConstant(dt);
    P_ = F * P_ * F.transpose();
    P_.block<3, 3>(0, 0).diagonal().array() += std::pow(o.position_noise, 2) * dt;
    P_.block<3, 3>(3, 3).diagonal().array() += std::pow(o.accel_noise, 2) * dt;
    for (int l = 0; l < kNumLegs; ++l) {
      const double n = stance[static_cast<std::size_t>(l)] ? o.stance_foot_noise : o.swing_foot_noise;
      P_.block<3, 3>(6 + 3 * l, 6 + 3 * l).diagonal().array() += n * n * dt;
    }
  }

  // ---- update: 12 position rows (every foot) + 3 velocity rows per stance foot
  int n_stance = 0;
  for (bool b : stance) n_stance += b ? 1 : 0;
  const int m = 12 + 3 * n_stance;
  // At most 24 rows: fixed-capacity matrices, no allocation in the loop.
  using MatH = Eigen::Matrix<double, Eigen::Dynamic, 18, 0, 24, 18>;
  using MatS = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 24, 24>;
  using VecM = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 24, 1>;
  MatH H = MatH::Zero(m, 18);
  VecM y(m), Rdiag(m);
  for (int l = 0; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    H.block<3, 3>(3 * l, 0) = -Eigen::Matrix3d::Identity();
    H.block<3, 3>(3 * l, 6 + 3 * l) = Eigen::Matrix3d::Identity();
    y.segment<3>(3 * l) = rel[L];
    // A swing foot's position row only keeps its state near the leg (it does not pull p).
    Rdiag.segment<3>(3 * l).setConstant(std::pow(o.kinematic_noise, 2) * (stance[L] ? 1.0 : 1e4));
  }
  for (int l = 0, row = 12; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    if (!stance[L]) continue;
    const Eigen::Vector3d foot_rel_vel = data_.foot_jacobian[L].rightCols<12>() * s.v;
    H.block<3, 3>(row, 3) = Eigen::Matrix3d::Identity();
    y.segment<3>(row) = roll_vel[L] - w_world.cross(rel[L]) - foot_rel_vel;
    Rdiag.segment<3>(row).setConstant(std::pow(o.velocity_noise, 2));
    row += 3;
  }
  const VecM innovation = y - H * x_;
  const Eigen::Matrix<double, Eigen::Dynamic, 18, 0, 24, 18> HP = H * P_;
  MatS S = HP * H.transpose();
  S.diagonal() += Rdiag;
  const Eigen::Matrix<double, 18, Eigen::Dynamic, 0, 18, 24> K =
      S.ldlt().solve(HP).transpose();  // P H' S^-1 (S, P symmetric)
  x_ += K * innovation;
  P_ = (Eigen::Matrix<double, 18, 18>::Identity() - K * H) * P_;
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  if (dt > 0) {
    const Eigen::Vector3d a_kf = (x_.segment<3>(3) - prev_velocity_) / dt;
    accel_lp_ += std::min(1.0, dt / o.acceleration_filter_time) * (a_kf - accel_lp_);
  }
  prev_velocity_ = x_.segment<3>(3);

  estimate_.pose.linear() = R;
  estimate_.pose.translation() = x_.head<3>();
  estimate_.linear_velocity = x_.segment<3>(3);
  estimate_.angular_velocity = w_world;
  for (int l = 0; l < kNumLegs; ++l) estimate_.feet[static_cast<std::size_t>(l)] = x_.segment<3>(6 + 3 * l);
  estimate_.stance = stance;
}

}  // namespace spot_control

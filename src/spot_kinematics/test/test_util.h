#pragma once
#include <random>

#include "spot_kinematics/model.h"

namespace spot_kinematics::test {

/// The package's URDF, loaded once.
inline const Model& SpotModel() {
  static const Model model = LoadDefaultModel();
  return model;
}

/// Uniform q inside the joint limits.
inline Vector12d RandomConfiguration(const Model& m, std::mt19937_64& rng, double shrink = 0.0) {
  Vector12d q;
  for (int i = 0; i < kNumJoints; ++i) {
    const double lo = m.q_lower(i) + shrink, hi = m.q_upper(i) - shrink;
    q(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

inline Eigen::Isometry3d RandomBase(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng));
  return t;
}

}  // namespace spot_kinematics::test

// The templated chain against spot_kinematics (agreement to 1e-12) and the rotation helpers.
#include <gtest/gtest.h>

#include <random>

#include "spot_kinematics/kinematics.h"
#include "spot_wbc/centroidal_chain.h"
#include "spot_wbc/rotation.h"
#include "spot_wbc/trajectory.h"
#include "test_util.h"

namespace spot_wbc {
namespace {

TEST(CentroidalChain, MatchesSpotKinematics) {
  const auto& model = test::SpotModel();
  const CentroidalChain chain(model);
  spot_kinematics::Data data(model);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double yaw = 3.0 * u(rng);
    const Eigen::Matrix3d Rh = YawRotation(yaw);
    Eigen::Matrix<double, 18, 1> q;
    for (int i = 0; i < 6; ++i) q(i) = (i < 3 ? 2.0 : 0.5) * u(rng);
    for (int j = 0; j < 12; ++j) {
      q(6 + j) = model.q_lower(j) + 0.5 * (u(rng) + 1.0) * (model.q_upper(j) - model.q_lower(j));
    }
    spot_kinematics::Vector18d v;
    for (int i = 0; i < 18; ++i) v(i) = 2.0 * u(rng);
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = q.head<3>();
    base.linear() = Rh * Eigen::AngleAxisd(q.segment<3>(3).norm(), q.segment<3>(3).normalized()).toRotationMatrix();
    spot_kinematics::ForwardKinematics(model, data, base, q.tail<12>());
    for (int l = 0; l < 4; ++l) {
      const Eigen::Vector3d p = chain.FootPosition<double>(l, Rh, q.data(), q.data() + 3, q.data() + 6 + 3 * l);
      EXPECT_LT((p - data.foot_position[static_cast<std::size_t>(l)]).norm(), 1e-12);
    }
    const Eigen::Vector3d c = chain.CenterOfMass<double>(Rh, q.data(), q.data() + 3, q.data() + 6);
    EXPECT_LT((c - spot_kinematics::CenterOfMass(model, data)).norm(), 1e-12);
    const Eigen::Vector3d h = chain.AngularMomentum<double>(Rh, q.data() + 3, q.data() + 6, v.data());
    const auto hg = spot_kinematics::ComputeCentroidalMomentum(model, data, v);
    EXPECT_LT((h - hg.tail<3>()).norm(), 1e-11 * (1.0 + hg.tail<3>().norm()));
  }
  EXPECT_NEAR(chain.total_mass, model.total_mass, 0.0);
}

TEST(Rotation, ExpMatchesAngleAxisIncludingSeriesBranch) {
  for (double scale : {0.0, 1e-9, 1e-5, 3e-3, 0.05, 0.3, 2.5}) {
    const Eigen::Vector3d phi = scale * Eigen::Vector3d(0.3, -0.8, 0.52).normalized();
    const Eigen::Matrix3d ref = scale == 0.0 ? Eigen::Matrix3d::Identity()
                                             : Eigen::AngleAxisd(scale, phi.normalized()).toRotationMatrix();
    EXPECT_LT((RotationExp<double>(phi) - ref).cwiseAbs().maxCoeff(), 1e-15) << scale;
    EXPECT_LT((RotationLog(ref) - phi).norm(), 1e-12) << scale;
    // sine vector = sin(angle) axis
    EXPECT_LT((RotationSineVector<double>(ref) - std::sin(scale) * (scale == 0.0 ? phi : phi.normalized())).norm(), 1e-15);
  }
}

TEST(Rotation, ExpDerivativesAreExactAtZero) {
  // d Exp / d phi at 0 is [e_i]x, and the second derivative d^2 Exp / d phi_i d phi_j at 0 is
  // (K_i K_j + K_j K_i) / 2: checks the Taylor branch through both AutoDiff orders.
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      Ad2 x[3];
      for (int k = 0; k < 3; ++k) {
        x[k].value() = Ad1(0.0, 3, k);
        x[k].derivatives().resize(1);
        x[k].derivatives()(0) = Ad1(k == j ? 1.0 : 0.0, AdVector::Zero(3));
      }
      const Mat3<Ad2> r = RotationExp(Vec3<Ad2>(x[0], x[1], x[2]));
      const Eigen::Matrix3d Ki = skew<double>(Eigen::Vector3d::Unit(i)), Kj = skew<double>(Eigen::Vector3d::Unit(j));
      const Eigen::Matrix3d d2 = 0.5 * (Ki * Kj + Kj * Ki);
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          EXPECT_NEAR(r(a, b).derivatives()(0).value(), Kj(a, b), 1e-15);
          EXPECT_NEAR(r(a, b).derivatives()(0).derivatives()(i), d2(a, b), 1e-15);
        }
      }
    }
  }
}

TEST(Rotation, LeftJacobianMatchesFiniteDifferences) {
  const Eigen::Vector3d phi(0.05, -0.07, 0.4), d(0.3, 0.1, -0.2);
  const double h = 1e-6;
  // Exp(phi + h d) Exp(phi)^T ~ exp(h [J_l d]x)
  const Eigen::Matrix3d dR = RotationExp<double>(Eigen::Vector3d(phi + h * d)) * RotationExp<double>(phi).transpose();
  const Eigen::Vector3d fd = RotationLog(dR) / h;
  EXPECT_LT((fd - LeftJacobian(phi) * d).norm(), 1e-6);  // O(h) forward difference
}

}  // namespace
}  // namespace spot_wbc

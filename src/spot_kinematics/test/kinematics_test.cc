#include <cmath>
#include <random>
#include <regex>

#include <gtest/gtest.h>

#include "spot_kinematics/data.h"
#include "spot_kinematics/kinematics.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

using test::SpotModel;

// ---------------------------------------------------------------------------------------------
// An independent chain: 4x4 homogeneous matrices, Rodrigues rotations and the joint origins /
// axes of SPOT_NOTES sec. 1 (source A), typed in here rather than read from the Model.
Eigen::Matrix4d translation(double x, double y, double z) {
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 1>(0, 3) << x, y, z;
  return t;
}
Eigen::Matrix4d rotation(const Eigen::Vector3d& axis, double angle) {
  const Eigen::Vector3d k = axis.normalized();
  Eigen::Matrix3d K;
  K << 0, -k.z(), k.y(), k.z(), 0, -k.x(), -k.y(), k.x(), 0;
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 3>(0, 0) = Eigen::Matrix3d::Identity() + std::sin(angle) * K +
                        (1 - std::cos(angle)) * K * K;
  return t;
}
struct ChainPoses {
  std::array<std::array<Eigen::Matrix4d, 3>, 4> link;  // hip, upper, lower per leg
  std::array<Eigen::Vector3d, 4> foot;
};
ChainPoses IndependentChain(const Eigen::Matrix4d& base, const Vector12d& q) {
  ChainPoses out;
  const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, 1, -1};
  for (int l = 0; l < 4; ++l) {
    Eigen::Matrix4d t = base * translation(sx[l] * 0.29785, sy[l] * 0.055, 0) *
                        rotation(Eigen::Vector3d::UnitX(), q(3 * l));
    out.link[l][0] = t;
    t = t * translation(0, sy[l] * 0.110945, 0) * rotation(Eigen::Vector3d::UnitY(), q(3 * l + 1));
    out.link[l][1] = t;
    t = t * translation(0.025, 0, -0.3205) * rotation(Eigen::Vector3d::UnitY(), q(3 * l + 2));
    out.link[l][2] = t;
    out.foot[l] = (t * Eigen::Vector4d(0, 0, -0.3365, 1)).head<3>();
  }
  return out;
}

TEST(ForwardKinematics, MatchesIndependentChain) {
  const Model& m = SpotModel();
  Data d(m);
  std::mt19937_64 rng(1);
  double worst = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const Vector12d q = test::RandomConfiguration(m, rng);
    const Eigen::Isometry3d base = test::RandomBase(rng);
    ForwardKinematics(m, d, base, q);
    const ChainPoses ref = IndependentChain(base.matrix(), q);
    for (int l = 0; l < 4; ++l) {
      worst = std::max(worst, (d.foot_position[l] - ref.foot[l]).norm());
      for (int k = 0; k < 3; ++k) {
        const auto bi = static_cast<std::size_t>(m.legs[l].bodies[k]);
        worst = std::max(worst, (d.body_pose[bi].matrix() - ref.link[l][k]).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(ForwardKinematics, MenagerieHomeStance) {
  // SPOT_NOTES sec. 1: (hx, hy, kn) = (0, 1.04, -1.8) puts the foot at (0.266, +-0.166, -0.4275)
  // in the body frame (computed with the spot_simple lengths 0.1108 / 0.3200, hence 2 mm tol).
  const Model& m = SpotModel();
  Data d(m);
  Vector12d q;
  for (int l = 0; l < 4; ++l) q.segment<3>(3 * l) << 0.0, 1.04, -1.8;
  ForwardKinematics(m, d, Eigen::Isometry3d::Identity(), q);
  EXPECT_NEAR(d.foot_position[0].x(), 0.266, 2e-3);
  EXPECT_NEAR(d.foot_position[0].y(), 0.166, 2e-3);
  EXPECT_NEAR(d.foot_position[1].y(), -0.166, 2e-3);
  EXPECT_NEAR(d.foot_position[2].x(), -0.29785 * 2 + 0.266, 2e-3);
  EXPECT_NEAR(d.foot_position[3].z(), -0.4275, 2e-3);
}

TEST(ForwardKinematics, SizeChecks) {
  const Model& m = SpotModel();
  Data d(m);
  try {
    ForwardKinematics(m, d, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(11));
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("expected 12, got 11"))) << e.what();
  }
  ForwardKinematics(m, d, Eigen::Isometry3d::Identity(), Vector12d::Zero());
  EXPECT_THROW((void)ComputeCentroidalMomentum(m, d, Eigen::VectorXd::Zero(12)),
               std::invalid_argument);
}

TEST(CenterOfMass, MatchesHandSum) {
  const Model& m = SpotModel();
  Data d(m);
  std::mt19937_64 rng(2);
  // Link masses and CoMs typed from the URDF (source A) so the sum is independent of the Model.
  const double m_hip = 1.68, m_upper = 2.34, m_lower = 0.35, m_body = 32.86;
  const Eigen::Vector3d c_body(0.006394396536052227, -9.812158532440662e-05, 0.0009113792330026627);
  const Eigen::Vector3d c_lower(0.00225794012658298, 4.607596201822162e-05, -0.1800822913646698);
  const Eigen::Vector3d c_upper_l(0.005142373498529196, -0.0024323679972440004, -0.12100915610790253);
  const Eigen::Vector3d c_upper_r(0.005142373498529196, 0.0024323677644133568, -0.12100915610790253);
  const Eigen::Vector3d c_hip_fl(-0.005374345928430557, 0.012841847725212574, 9.875232353806496e-05);
  const Eigen::Vector3d c_hip_other(-0.005374345928430557, -0.012841847725212574, -9.875232353806496e-05);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector12d q = test::RandomConfiguration(m, rng);
    const Eigen::Isometry3d base = test::RandomBase(rng);
    const ChainPoses ref = IndependentChain(base.matrix(), q);
    auto pt = [](const Eigen::Matrix4d& t, const Eigen::Vector3d& p) {
      return (t * p.homogeneous()).head<3>().eval();
    };
    Eigen::Vector3d sum = m_body * (base * c_body);
    double mass = m_body;
    for (int l = 0; l < 4; ++l) {
      sum += m_hip * pt(ref.link[l][0], l == 0 ? c_hip_fl : c_hip_other);
      sum += m_upper * pt(ref.link[l][1], (l == 0 || l == 2) ? c_upper_l : c_upper_r);
      sum += m_lower * pt(ref.link[l][2], c_lower);
      mass += m_hip + m_upper + m_lower;
    }
    const Eigen::Vector3d com = CenterOfMass(m, d, base, q);
    EXPECT_LT((com - sum / mass).norm(), 1e-12);
  }
}

/// Central difference of f along v (the base integrates with IntegrateBase()).
template <typename F>
Eigen::MatrixXd CentralDifference(const Eigen::Isometry3d& base, const Vector12d& q,
                                  const Vector18d& v, double h, F f) {
  const Eigen::MatrixXd plus = f(IntegrateBase(base, v, h), (q + h * v.tail<12>()).eval());
  const Eigen::MatrixXd minus = f(IntegrateBase(base, v, -h), (q - h * v.tail<12>()).eval());
  return (plus - minus) / (2 * h);
}

// Central differences with h = 1e-5: truncation ~ h^2 |f'''| ~ 1e-10, round-off ~ eps/h ~ 1e-11;
// the tolerance 1e-7 leaves three orders of margin and still catches any wrong column (O(0.1)).
constexpr double kFdStep = 1e-5;
constexpr double kFdTol = 1e-7;

TEST(Jacobians, FootAndComMatchFiniteDifferences) {
  const Model& m = SpotModel();
  Data d(m), d2(m);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vector12d q = test::RandomConfiguration(m, rng);
    const Eigen::Isometry3d base = test::RandomBase(rng);
    ComputeKinematics(m, d, base, q);
    for (int k = 0; k < kNv; ++k) {  // column by column: unit velocities
      Vector18d v = Vector18d::Zero();
      v(k) = 1.0;
      const Eigen::MatrixXd fd = CentralDifference(base, q, v, kFdStep,
          [&](const Eigen::Isometry3d& b, const Vector12d& qq) {
            ForwardKinematics(m, d2, b, qq);
            Eigen::MatrixXd out(3, 5);
            for (int l = 0; l < 4; ++l) out.col(l) = d2.foot_position[l];
            out.col(4) = CenterOfMass(m, d2);
            return out;
          });
      for (int l = 0; l < 4; ++l) {
        EXPECT_LT((d.foot_jacobian[l].col(k) - fd.col(l)).norm(), kFdTol) << "leg " << l << " col " << k;
      }
      EXPECT_LT((d.com_jacobian.col(k) - fd.col(4)).norm(), kFdTol) << "com col " << k;
    }
  }
}

TEST(Centroidal, MomentumMatchesFiniteDifferencesOfBodyMotion) {
  // h_G from the definition: sum_i m_i c_i dot and sum_i (c_i - c) x m_i c_i dot + I_i^w w_i,
  // with c_i dot and w_i (from R dot R^T) taken by central differences of the body poses.
  const Model& m = SpotModel();
  Data d(m), dp(m), dm(m);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  const double h = kFdStep;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector12d q = test::RandomConfiguration(m, rng);
    const Eigen::Isometry3d base = test::RandomBase(rng);
    Vector18d v;
    for (int i = 0; i < kNv; ++i) v(i) = n(rng);
    ForwardKinematics(m, d, base, q);
    const Eigen::Matrix<double, 6, 1> hg = ComputeCentroidalMomentum(m, d, v);
    ForwardKinematics(m, dp, IntegrateBase(base, v, h), q + h * v.tail<12>());
    ForwardKinematics(m, dm, IntegrateBase(base, v, -h), q - h * v.tail<12>());
    const Eigen::Vector3d c = CenterOfMass(m, d);
    Eigen::Matrix<double, 6, 1> ref = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < m.bodies.size(); ++i) {
      const Body& b = m.bodies[i];
      const Eigen::Vector3d cdot = (dp.com_world[i] - dm.com_world[i]) / (2 * h);
      const Eigen::Matrix3d Rdot = (dp.body_pose[i].linear() - dm.body_pose[i].linear()) / (2 * h);
      const Eigen::Matrix3d W = Rdot * d.body_pose[i].linear().transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      const Eigen::Matrix3d R = d.body_pose[i].linear();
      ref.head<3>() += b.mass * cdot;
      ref.tail<3>() += b.mass * (d.com_world[i] - c).cross(cdot) + R * b.inertia * R.transpose() * w;
    }
    // |v| ~ 4 and masses up to 33 kg: scale the derivative tolerance by 1e2.
    EXPECT_LT((hg - ref).norm(), 1e2 * kFdTol) << "trial " << trial;
    // Linear part equals M * J_com v exactly (same algorithm family, different code path).
    ComputeComJacobian(m, d);
    EXPECT_LT((hg.head<3>() - m.total_mass * d.com_jacobian * v).norm(), 1e-10);
  }
}

}  // namespace
}  // namespace spot_kinematics

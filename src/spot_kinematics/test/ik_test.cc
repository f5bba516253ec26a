#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "spot_kinematics/data.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/kinematics.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

using test::SpotModel;
constexpr int kSamplesPerLeg = 100000;

TEST(LegFk, AgreesWithWholeBodyFk) {
  const Model& m = SpotModel();
  Data d(m);
  std::mt19937_64 rng(10);
  for (int t = 0; t < 100; ++t) {
    const Vector12d q = test::RandomConfiguration(m, rng);
    ForwardKinematics(m, d, Eigen::Isometry3d::Identity(), q);
    for (Leg leg : kAllLegs) {
      const int l = LegIndex(leg);
      EXPECT_LT((LegForwardKinematics(m, leg, q.segment<3>(3 * l)) - d.foot_position[l]).norm(),
                1e-14);
    }
  }
}

// FK(IK(p)) = p for random reachable targets, both knee branches. Targets come from FK of
// angles drawn over the whole geometric workspace (not only inside the limits): the IK must find
// the point (status success or joint limit, whose q is the unclamped exact solution).
TEST(LegIk, FkOfIkReproducesTargets) {
  const Model& m = SpotModel();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> hx(-1.4, 1.4), hy(-3.0, 3.0);
  std::uniform_real_distribution<double> kn_back(-3.0, -0.1), kn_front(0.0, 2.9);
  for (Leg leg : kAllLegs) {
    double worst = 0.0;
    int geometric_failures = 0, successes = 0;
    for (int i = 0; i < kSamplesPerLeg; ++i) {
      const bool back = (i % 2) == 0;
      const KneeBranch branch = back ? KneeBranch::kBackward : KneeBranch::kForward;
      const Eigen::Vector3d q(hx(rng), hy(rng), back ? kn_back(rng) : kn_front(rng));
      const Eigen::Vector3d p = LegForwardKinematics(m, leg, q);
      const LegIkResult r = LegInverseKinematics(m, leg, p, branch);
      if (r.status != IkStatus::kSuccess && r.status != IkStatus::kJointLimit) {
        ++geometric_failures;
        continue;
      }
      successes += r.is_success();
      worst = std::max(worst, (LegForwardKinematics(m, leg, r.q) - p).norm());
    }
    EXPECT_EQ(geometric_failures, 0) << LegName(leg);
    EXPECT_LT(worst, 1e-9) << LegName(leg);
    EXPECT_GT(successes, kSamplesPerLeg / 20) << LegName(leg);  // the in-limit set is not empty
  }
}

// IK(FK(q)) = q for q inside the limits with the foot below the hip (the IK's hip_x branch) on
// the backward knee branch (all of Spot's knee range, q_knee <= -0.2476 < -0.0779).
TEST(LegIk, IkOfFkRecoversJointAnglesInsideLimits) {
  const Model& m = SpotModel();
  std::mt19937_64 rng(12);
  for (Leg leg : kAllLegs) {
    const int l = LegIndex(leg);
    double worst = 0.0;
    int tested = 0;
    for (int i = 0; i < kSamplesPerLeg; ++i) {
      const Eigen::Vector3d q = test::RandomConfiguration(m, rng, 1e-6).segment<3>(3 * l);
      const Eigen::Vector3d p = LegForwardKinematics(m, leg, q);
      // Foot height in the hip frame (below the hip_x axis means the IK's branch).
      const Eigen::Vector3d ph = Eigen::AngleAxisd(-q(0), Eigen::Vector3d::UnitX()) *
                                 (p - m.leg(leg).hip_x_origin);
      if (ph.z() > -0.05) continue;
      ++tested;
      const LegIkResult r = LegInverseKinematics(m, leg, p);
      ASSERT_TRUE(r.is_success()) << r.message(m, leg) << " q = " << q.transpose();
      worst = std::max(worst, (r.q - q).cwiseAbs().maxCoeff());
    }
    EXPECT_GT(tested, kSamplesPerLeg / 2) << LegName(leg);
    EXPECT_LT(worst, 1e-9) << LegName(leg);
  }
}

TEST(LegIk, UnreachableTargetsGiveErrorValues) {
  const Model& m = SpotModel();
  const Leg leg = Leg::kFrontLeft;
  const LegGeometry& g = m.leg(leg);
  EXPECT_EQ(LegInverseKinematics(m, leg, g.hip_x_origin + Eigen::Vector3d(0, 0.11, -2.0)).status,
            IkStatus::kTooFar);
  // Right under the hip_y axis, closer than the folded leg |L2 - L3| ~ 0.015 m allows.
  EXPECT_EQ(LegInverseKinematics(m, leg, g.hip_x_origin + g.hip_y_origin +
                                             Eigen::Vector3d(0, 0, -0.001)).status,
            IkStatus::kTooClose);
  EXPECT_EQ(LegInverseKinematics(m, leg, g.hip_x_origin + Eigen::Vector3d(0.1, 0.0, -0.05)).status,
            IkStatus::kInsideHipOffset);
  EXPECT_EQ(LegInverseKinematics(m, leg, Eigen::Vector3d(NAN, 0, 0)).status, IkStatus::kNonFinite);
  // Abduction of 1.0 rad > 0.785: reported as the hip_x upper limit.
  const Eigen::Vector3d p = LegForwardKinematics(m, leg, Eigen::Vector3d(1.0, 0.8, -1.5));
  const LegIkResult r = LegInverseKinematics(m, leg, p);
  EXPECT_EQ(r.status, IkStatus::kJointLimit);
  EXPECT_EQ(r.joint, 0);
  EXPECT_TRUE(r.upper);
  EXPECT_NEAR(r.limit, 0.78539816339744827899, 1e-15);
  EXPECT_NEAR(r.q(0), 1.0, 1e-9);
  EXPECT_NE(r.message(m, leg).find("front_left_hip_x"), std::string::npos) << r.message(m, leg);
  // The forward knee branch lies outside Spot's knee range: knee upper limit.
  const LegIkResult f = LegInverseKinematics(m, leg, LegForwardKinematics(
      m, leg, Eigen::Vector3d(0.0, 0.8, -1.5)), KneeBranch::kForward);
  EXPECT_EQ(f.status, IkStatus::kJointLimit);
  EXPECT_EQ(f.joint, 2);
  EXPECT_TRUE(f.upper);
}

// LegWorkspaceMargin >= 0 exactly when the IK (limit_tol 0) succeeds, with the same angles; it
// decreases continuously outside. Targets: uniform in a 1.6 m cube around each hip, which covers
// the in-limit workspace, the joint-limit band, the folded core and the far outside.
TEST(LegIk, WorkspaceMarginAgreesWithIk) {
  const Model& m = SpotModel();
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (Leg leg : kAllLegs) {
    int inside = 0, outside = 0;
    for (int i = 0; i < kSamplesPerLeg; ++i) {
      const Eigen::Vector3d p = m.leg(leg).hip_x_origin + Eigen::Vector3d(u(rng), u(rng), u(rng));
      Eigen::Vector3d q;
      const double margin = LegWorkspaceMargin(m, leg, p, KneeBranch::kBackward, &q);
      ASSERT_TRUE(std::isfinite(margin) && q.allFinite());
      const LegIkResult r = LegInverseKinematics(m, leg, p, KneeBranch::kBackward, 0.0);
      if (std::abs(margin) < 1e-9) continue;  // round-off at the boundary
      ASSERT_EQ(margin > 0.0, r.is_success()) << LegName(leg) << " p = " << p.transpose()
                                              << " margin " << margin << " " << r.message(m, leg);
      if (r.is_success()) {
        ++inside;
        EXPECT_LT((q - r.q).cwiseAbs().maxCoeff(), 1e-12);
        // The margin is the distance of the nearest joint to its limit.
        double slack = 1e9;
        for (int k = 0; k < 3; ++k) {
          slack = std::min({slack, r.q(k) - m.q_lower(3 * LegIndex(leg) + k),
                            m.q_upper(3 * LegIndex(leg) + k) - r.q(k)});
        }
        EXPECT_NEAR(margin, slack, 1e-12);
      } else {
        ++outside;
      }
    }
    EXPECT_GT(inside, kSamplesPerLeg / 50) << LegName(leg);
    EXPECT_GT(outside, kSamplesPerLeg / 2) << LegName(leg);
  }
  // Beyond the stretched leg the margin keeps falling with the distance (a search can climb it).
  const Leg leg = Leg::kFrontLeft;
  const Eigen::Vector3d down = m.leg(leg).hip_x_origin + Eigen::Vector3d(0.0, 0.111, 0.0);
  double last = LegWorkspaceMargin(m, leg, down + Eigen::Vector3d(0, 0, -0.5));
  for (double depth = 0.7; depth < 1.5; depth += 0.1) {
    const double now = LegWorkspaceMargin(m, leg, down + Eigen::Vector3d(0, 0, -depth));
    EXPECT_LT(now, last) << depth;
    last = now;
  }
  EXPECT_EQ(LegWorkspaceMargin(m, leg, Eigen::Vector3d(NAN, 0, 0)),
            -std::numeric_limits<double>::infinity());
}

TEST(LegIk, KneeOffsetAndFootRadiusCorrection) {
  // SPOT_NOTES sec. 6: the sphere centre, not the sole, is the IK target; with the 0.025 m knee
  // offset the knee at hy = 0 must be 0.025 m ahead of the hip_y axis.
  const Model& m = SpotModel();
  const Eigen::Vector3d contact(0.30, 0.17, -0.45);
  const Eigen::Vector3d target = FootTargetFromContact(m, contact);
  EXPECT_NEAR(target.z(), -0.45 + 0.036, 1e-15);
  const LegIkResult r = LegInverseKinematics(m, Leg::kFrontLeft, target);
  ASSERT_TRUE(r.is_success()) << r.message(m, Leg::kFrontLeft);
  EXPECT_LT((LegForwardKinematics(m, Leg::kFrontLeft, r.q) - target).norm(), 1e-12);
  // Straight leg along the hip-knee line: q_knee = -atan2(0.025, 0.3205) is the stretch point.
  const double delta = std::atan2(0.025, 0.3205);
  const Eigen::Vector3d p = LegForwardKinematics(m, Leg::kFrontLeft, Eigen::Vector3d(0, 0.3, -delta));
  const Eigen::Vector3d ph = p - m.leg(Leg::kFrontLeft).hip_x_origin - m.leg(Leg::kFrontLeft).hip_y_origin;
  EXPECT_NEAR(std::hypot(ph.x(), ph.z()), std::hypot(0.025, 0.3205) + 0.3365, 1e-12);
}

TEST(WholeBodyIk, NominalStanceAndFailingLeg) {
  const Model& m = SpotModel();
  Data d(m);
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() << 1.0, 2.0, 0.45;
  base.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::array<Eigen::Vector3d, 4> feet;
  const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, 1, -1};
  for (int l = 0; l < 4; ++l) {
    feet[l] = base * Eigen::Vector3d(sx[l] * 0.3, sy[l] * 0.166, -0.45 + 0.036);
  }
  const IkResult r = InverseKinematics(m, base, feet);
  ASSERT_TRUE(r.is_success()) << r.message(m);
  ForwardKinematics(m, d, base, r.q);
  for (int l = 0; l < 4; ++l) EXPECT_LT((d.foot_position[l] - feet[l]).norm(), 1e-12);
  feet[2] = base * Eigen::Vector3d(-1.5, 0.166, -0.4);
  const IkResult bad = InverseKinematics(m, base, feet);
  EXPECT_FALSE(bad.is_success());
  ASSERT_TRUE(bad.failed_leg.has_value());
  EXPECT_EQ(*bad.failed_leg, Leg::kRearLeft);
  EXPECT_EQ(bad.status, IkStatus::kTooFar);
  EXPECT_NE(bad.message(m).find("rear_left"), std::string::npos);
}

}  // namespace
}  // namespace spot_kinematics

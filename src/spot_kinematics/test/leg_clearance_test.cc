#include "spot_kinematics/leg_clearance.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "spot_kinematics/body_pose.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/kinematics.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

using test::SpotModel;

Stone box(double x0, double y0, double x1, double y1, double z, bool clockwise = false) {
  Stone s;
  s.name = "b";
  s.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  if (clockwise) std::reverse(s.polygon.begin(), s.polygon.end());
  s.z = z;
  return s;
}

TEST(LegClearance, StoneSignedDistanceClosedForms) {
  for (bool cw : {false, true}) {
    const Stone s = box(0, 0, 1, 1, 0.0, cw);
    EXPECT_NEAR(StoneSignedDistance(s, {0.5, 0.5, 0.5}), 0.5, 1e-12);          // above the top
    EXPECT_NEAR(StoneSignedDistance(s, {2.0, 0.5, -5.0}), 1.0, 1e-12);         // beside, in the pit
    EXPECT_NEAR(StoneSignedDistance(s, {1.3, 1.4, 0.4}), std::hypot(0.5, 0.4), 1e-12);  // corner
    EXPECT_NEAR(StoneSignedDistance(s, {0.5, 0.9, -0.05}), -0.05, 1e-12);      // inside, near top
    EXPECT_NEAR(StoneSignedDistance(s, {0.5, 0.97, -0.5}), -0.03, 1e-12);      // inside, near side
  }
}

TEST(LegClearance, CapsuleClearanceMatchesDenseSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Terrain t;
  // A rotated pentagon-ish convex stone and a box, at different heights.
  Stone p;
  for (int i = 0; i < 5; ++i) {
    const double a = 0.3 + i * 2 * M_PI / 5;
    p.polygon.emplace_back(0.3 * std::cos(a), 0.25 * std::sin(a));
  }
  p.z = 0.05;
  t.stones = {p, box(0.4, -0.2, 0.8, 0.2, -0.1)};
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng) * 0.5, 0.2 * u(rng));
    const Eigen::Vector3d b(u(rng), u(rng) * 0.5, 0.2 * u(rng));
    const double r = 0.02;
    const double got = CapsuleClearance(t, a, b, r, 10.0);
    double brute = 10.0;
    for (int i = 0; i <= 4000; ++i) {
      const Eigen::Vector3d x = a + (i / 4000.0) * (b - a);
      for (const Stone& s : t.stones) brute = std::min(brute, StoneSignedDistance(s, x) - r);
    }
    // Golden section to 1e-4 of the segment, the samples 1/4000 apart, the distance 1-Lipschitz.
    EXPECT_NEAR(got, brute, 2e-4 * (b - a).norm() + 1e-9) << trial;
  }
  // The cap: a segment far above everything reports the cap.
  EXPECT_DOUBLE_EQ(CapsuleClearance(t, {0, 0, 5}, {0.1, 0, 5}, 0.02, 0.5), 0.5);
}

TEST(LegClearance, ShapesAreTheUrdfCylinders) {
  const Model& m = SpotModel();
  const LegShapes s = LoadDefaultLegShapes(m);
  for (Leg leg : kAllLegs) {
    const auto& up = s.capsules[static_cast<std::size_t>(LegIndex(leg))][0];
    const auto& lo = s.capsules[static_cast<std::size_t>(LegIndex(leg))][1];
    EXPECT_EQ(up.body, m.leg(leg).bodies[1]);
    EXPECT_EQ(lo.body, m.leg(leg).bodies[2]);
    EXPECT_DOUBLE_EQ(up.radius, 0.035);
    EXPECT_DOUBLE_EQ(lo.radius, 0.02);
    // spot.urdf: lower leg cylinder centred at (0, 0, -0.15025), length 0.3005, along z.
    EXPECT_NEAR((lo.a - Eigen::Vector3d(0, 0, 0)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((lo.b - Eigen::Vector3d(0, 0, -0.3005)).norm(), 0.0, 1e-12);
    EXPECT_NEAR((up.a - up.b).norm(), 0.25147, 1e-12);
  }
  EXPECT_THROW((void)ParseLegShapes(m, "<robot name='x'><link name='a'/></robot>"), UrdfError);
}

/// The standing robot on one large flat stone: the feet touch it (clearance 0), and each leg
/// capsule's clearance is its lowest end's height minus its radius (the closed form for a
/// plane); a stone 0.15 m higher whose edge is 0.12 m behind a front foot cuts its lower leg, which
/// trails behind and above the foot.
TEST(LegClearance, StandingLegsAndAHigherStoneBehindAFoot) {
  const Model& m = SpotModel();
  const LegShapes shapes = LoadDefaultLegShapes(m);
  Data d(m);
  BodyPose body;
  body.xyz = Eigen::Vector3d(0, 0, 0.45);
  const std::array<Eigen::Vector3d, 4> feet = {Eigen::Vector3d(0.3, 0.17, 0), Eigen::Vector3d(0.3, -0.17, 0),
                                               Eigen::Vector3d(-0.3, 0.17, 0), Eigen::Vector3d(-0.3, -0.17, 0)};
  Vector12d q;
  const Eigen::Isometry3d base = body.transform();
  for (Leg leg : kAllLegs) {
    const int l = LegIndex(leg);
    const auto r = LegInverseKinematics(m, leg, base.inverse() * FootTargetFromContact(m, feet[static_cast<std::size_t>(l)]));
    ASSERT_TRUE(r.is_success());
    q.segment<3>(3 * l) = r.q;
  }
  ForwardKinematics(m, d, base, q);
  Terrain flat;
  flat.stones = {box(-1, -1, 1, 1, 0.0)};
  for (Leg leg : kAllLegs) {
    const auto L = static_cast<std::size_t>(LegIndex(leg));
    const LegClearance c = ComputeLegClearance(m, d, shapes, leg, flat);
    EXPECT_NEAR(c.foot, 0.0, 1e-9);
    for (std::size_t k = 0; k < 2; ++k) {
      const auto& cap = shapes.capsules[L][k];
      const auto& T = d.body_pose[static_cast<std::size_t>(cap.body)];
      const double expect = std::min((T * cap.a).z(), (T * cap.b).z()) - cap.radius;
      EXPECT_NEAR(k == 0 ? c.upper_leg : c.lower_leg, expect, 1e-6);
    }
    EXPECT_GT(c.lower_leg, 0.02);  // the shin stands clear of its own stone
  }
  Terrain step = flat;
  step.stones = {box(0.18, 0.0, 0.6, 0.4, 0.0), box(-0.2, 0.0, 0.18, 0.4, 0.15)};
  const LegClearance c = ComputeLegClearance(m, d, shapes, Leg::kFrontLeft, step);
  EXPECT_LT(c.lower_leg, 0.0);
  EXPECT_NEAR(c.foot, 0.0, 1e-9);
}

}  // namespace
}  // namespace spot_kinematics

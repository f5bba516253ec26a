// JointTrajectory sampling and the gait-to-trajectory builder.
#include <gtest/gtest.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include "spot_control/gait_trajectory.h"
#include "spot_control/joint_trajectory.h"
#include "test_util.h"

namespace spot_control {
namespace {
using spot_kinematics::Vector12d;

using test::model;

TEST(JointTrajectory, HermiteSamplingReproducesACubicAndHoldsTheEnds) {
  // q(t) = t^3 per joint, v = 3 t^2: cubic Hermite through (q, v) is exact for cubics.
  JointTrajectory tr;
  for (double t : {0.0, 0.3, 1.0}) {
    tr.t.push_back(t);
    tr.q.push_back(Vector12d::Constant(t * t * t));
    tr.v.push_back(Vector12d::Constant(3 * t * t));
  }
  tr.validate();
  for (double t : {0.0, 0.1, 0.3, 0.55, 0.99, 1.0}) {
    EXPECT_NEAR(tr.sample(t).q(5), t * t * t, 1e-14) << t;
  }
  EXPECT_NEAR(tr.sample(-1.0).q(0), 0.0, 1e-15);
  EXPECT_NEAR(tr.sample(2.0).q(0), 1.0, 1e-15);
  EXPECT_NEAR(tr.sample(2.0).v(0), 0.0, 1e-15);  // held beyond the end
  EXPECT_NEAR(tr.sample(0.65).v(0), 0.5 * (3 * 0.09) + 0.5 * 3.0, 1e-14);  // linear in v
  EXPECT_FALSE(tr.sample(0.5).base.has_value());
}

TEST(JointTrajectory, ValidateNamesTheProblem) {
  JointTrajectory tr;
  EXPECT_THROW(tr.validate(), std::invalid_argument);
  tr.t = {0.0, 1.0};
  tr.q = {Vector12d::Zero(), Vector12d::Zero()};
  tr.v = {Vector12d::Zero()};
  try {
    tr.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("v has 1 entries, expected 2"), std::string::npos) << e.what();
  }
  tr.v.push_back(Vector12d::Zero());
  tr.t = {0.0, 0.0};
  EXPECT_THROW(tr.validate(), std::invalid_argument);
  tr.t = {0.0, 1.0};
  tr.validate();
  tr.base = {Eigen::Isometry3d::Identity()};
  EXPECT_THROW(tr.validate(), std::invalid_argument);
}

TEST(GaitTrajectory, MinJerkAndStaticForces) {
  EXPECT_EQ(MinJerk(0.0), 0.0);
  EXPECT_EQ(MinJerk(1.0), 1.0);
  EXPECT_NEAR(MinJerk(0.5), 0.5, 1e-15);
  EXPECT_NEAR((MinJerk(1e-4) - MinJerk(0.0)) / 1e-4, 0.0, 1e-6);  // zero end velocity
  const std::array<Eigen::Vector3d, 4> feet = {Eigen::Vector3d(0.3, 0.17, 0), Eigen::Vector3d(0.3, -0.17, 0),
                                               Eigen::Vector3d(-0.3, 0.17, 0), Eigen::Vector3d(-0.3, -0.17, 0)};
  const Eigen::Vector3d com(-0.05, -0.05, 0.45);  // inside the FR-RL-RR triangle too
  for (const std::array<double, 4>& w : {std::array<double, 4>{1, 1, 1, 1}, std::array<double, 4>{0, 1, 1, 1}}) {
    const auto f = StaticContactForces(feet, w, com, 500.0);
    double fz = 0, mx = 0, my = 0;
    for (int i = 0; i < 4; ++i) {
      fz += f[i].z();
      mx += f[i].z() * (feet[i].y() - com.y());
      my += f[i].z() * (feet[i].x() - com.x());
      EXPECT_GE(f[i].z(), 0.0);
    }
    EXPECT_NEAR(fz, 500.0, 1e-9);
    EXPECT_NEAR(mx, 0.0, 1e-9);
    EXPECT_NEAR(my, 0.0, 1e-9);
    if (w[0] == 0) {
      EXPECT_EQ(f[0].z(), 0.0);
    }
  }
}

class FromGait : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(2, 0.15),
                                              test::FlatKinematicsTerrain());
    ASSERT_TRUE(g.is_success()) << g.message;
    stances_ = g.stances;
    traj_ = TrajectoryFromGait(model(), stances_, opt_, &stats_);
  }
  GaitTrajectoryOptions opt_;
  GaitTrajectoryStats stats_;
  std::vector<spot_kinematics::Stance> stances_;
  JointTrajectory traj_;
};

TEST_F(FromGait, StartsAndEndsAtTheStancesAndLiftsTheSwingFoot) {
  ASSERT_EQ(traj_.footholds.size(), stances_.size() - 1);
  EXPECT_EQ(stats_.ik_fallbacks, 0);
  EXPECT_EQ(stats_.knots, static_cast<int>(traj_.size()));
  EXPECT_LT((traj_.q.front() - stances_.front().q).norm(), 1e-9);
  EXPECT_LT((traj_.base.back().translation() - stances_.back().body.transform().translation()).norm(), 1e-12);
  spot_kinematics::Data data(model());
  for (std::size_t k = 0; k < traj_.footholds.size(); ++k) {
    const PlannedFoothold& f = traj_.footholds[k];
    const int leg = spot_kinematics::LegIndex(f.leg);
    EXPECT_EQ(f.leg, *stances_[k + 1].swing);
    // At touchdown the swing foot's sphere centre is on its foothold.
    const auto s = traj_.sample(f.touchdown_time);
    const auto& p = spot_kinematics::FootPositions(model(), data, *s.base, s.q);
    EXPECT_LT((p[static_cast<std::size_t>(leg)] - spot_kinematics::FootTargetFromContact(model(), f.contact)).norm(), 1e-6);
    // Mid-swing it is swing_height above the ground, and not in contact.
    const auto m = traj_.sample(f.touchdown_time - opt_.swing_duration / 2);
    const auto& pm = spot_kinematics::FootPositions(model(), data, *m.base, m.q);
    EXPECT_NEAR(pm[static_cast<std::size_t>(leg)].z() - model().foot_radius, opt_.swing_height, 1e-6);
    EXPECT_FALSE((*m.in_contact)[static_cast<std::size_t>(leg)]);
    EXPECT_EQ((*m.contact_force)[static_cast<std::size_t>(leg)].norm(), 0.0);
  }
  // v is the derivative of q (central differences of a smooth path).
  for (std::size_t i = 1; i + 1 < traj_.size(); i += 37) {
    const double h = 1e-4;
    const Vector12d dq = (traj_.sample(traj_.t[i] + h).q - traj_.sample(traj_.t[i] - h).q) / (2 * h);
    EXPECT_LT((dq - traj_.v[i]).cwiseAbs().maxCoeff(), 0.02) << traj_.t[i];
  }
}

TEST_F(FromGait, StanceFeetOnlyRollAndTheBodyShiftObeysTheZmpRule) {
  spot_kinematics::Data data(model());
  for (std::size_t i = 0; i < traj_.size(); ++i) {
    const auto& p = spot_kinematics::FootPositions(model(), data, traj_.base[i], traj_.q[i]);
    for (int l = 0; l < 4; ++l) {
      if (!traj_.in_contact[i][static_cast<std::size_t>(l)]) continue;
      // Sphere centre at radius height (no sinking, no lifting) ...
      EXPECT_NEAR(p[static_cast<std::size_t>(l)].z(), model().foot_radius, 1e-9);
    }
  }
  // ... and each shift lasts long enough for the ZMP rule.
  EXPECT_GT(traj_.end_time(), opt_.initial_hold + 2 * (opt_.shift_duration + opt_.swing_duration));
}

TEST(GaitTrajectoryErrors, RejectsStancesWithoutSupportAndBadOptions) {
  const auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(1, 0.15), test::FlatKinematicsTerrain());
  ASSERT_TRUE(g.is_success());
  auto st = g.stances;
  EXPECT_THROW((void)TrajectoryFromGait(model(), {}), std::invalid_argument);
  GaitTrajectoryOptions o;
  o.knot_dt = 0;
  EXPECT_THROW((void)TrajectoryFromGait(model(), st, o), std::invalid_argument);
  st[1].support.reset();
  EXPECT_THROW((void)TrajectoryFromGait(model(), st), std::invalid_argument);
}

// A swing foot lifts from where its sphere rolled to during the stance (not from the planned
// foothold: dropping the rolling offset at lift-off made the reference jump by it, up to 0.14
// rad at a knee on the default terrain) and still lands on its planned foothold.
TEST(GaitTrajectoryRolling, SwingStartsWhereTheStanceFootRolledTo) {
  const auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(4, 0.25),
                                            test::FlatKinematicsTerrain());
  ASSERT_TRUE(g.is_success()) << g.message;
  const GaitTrajectoryOptions opt;
  const JointTrajectory traj = TrajectoryFromGait(model(), g.stances, opt);
  spot_kinematics::Data data(model());
  auto foot = [&](double t, int leg) {
    const auto s = traj.sample(t);
    return spot_kinematics::FootPositions(model(), data, *s.base, s.q)[static_cast<std::size_t>(leg)];
  };
  double largest_roll = 0.0;
  for (std::size_t k = 0; k < traj.footholds.size(); ++k) {
    const PlannedFoothold& f = traj.footholds[k];
    const int leg = spot_kinematics::LegIndex(f.leg);
    const double t0 = f.touchdown_time - opt.swing_duration;
    // Lift-off: continuous within 0.5 mm over +-1 knot (min-jerk barely moves there) ...
    const Eigen::Vector3d before = foot(t0 - opt.knot_dt, leg), after = foot(t0 + opt.knot_dt, leg);
    EXPECT_LT((after - before).norm(), 5e-4) << "swing " << k << " at t " << t0;
    // ... from the rolled stance position, which differs from the planned foothold ...
    const Eigen::Vector3d planned = spot_kinematics::FootTargetFromContact(
        model(), g.stances[k].feet[static_cast<std::size_t>(leg)]);
    largest_roll = std::max(largest_roll, (before - planned).norm());
    // ... and touch-down on the planned foothold.
    EXPECT_LT((foot(f.touchdown_time, leg) - spot_kinematics::FootTargetFromContact(model(), f.contact)).norm(), 1e-6);
  }
  // The walk rolls the feet by millimetres (else the lift-off check above could not fail).
  EXPECT_GT(largest_roll, 2e-3);
}


// A swing foot whose straight path passes another foot closer than swing_clearance (front feet
// 0.13 m apart) bulges outward, away from the body's midline, by at most swing_max_bulge; with
// the feet at hip width (0.34 m apart) nothing bulges; swing_clearance 0 gives the straight path.
TEST(GaitTrajectory, SwingPathsBulgeOutwardPastNearbyFeet) {
  spot_kinematics::Data data(model());
  {
    const auto wide = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(2, 0.15),
                                                 test::FlatKinematicsTerrain());
    ASSERT_TRUE(wide.is_success()) << wide.message;
    GaitTrajectoryStats st;
    (void)TrajectoryFromGait(model(), wide.stances, {}, &st);
    EXPECT_EQ(st.bulged_swings, 0);
  }
  const auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(3, 0.15, 0.065),
                                            test::FlatKinematicsTerrain());
  ASSERT_TRUE(g.is_success()) << g.message;
  GaitTrajectoryOptions bulged, straight;
  straight.swing_clearance = 0.0;
  GaitTrajectoryStats st;
  const JointTrajectory tb = TrajectoryFromGait(model(), g.stances, bulged, &st);
  const JointTrajectory ts = TrajectoryFromGait(model(), g.stances, straight);
  ASSERT_EQ(tb.footholds.size(), ts.footholds.size());
  EXPECT_GT(st.bulged_swings, 0);
  EXPECT_LE(st.max_swing_bulge, bulged.swing_max_bulge + 1e-12);
  int outward = 0;
  for (const PlannedFoothold& f : tb.footholds) {
    const auto L = static_cast<std::size_t>(spot_kinematics::LegIndex(f.leg));
    const double t_mid = f.touchdown_time - bulged.swing_duration / 2;
    const auto mb = tb.sample(t_mid);
    const auto ms = ts.sample(t_mid);
    const Eigen::Vector3d pb = spot_kinematics::FootPositions(model(), data, *mb.base, mb.q)[L];
    const Eigen::Vector3d ps = spot_kinematics::FootPositions(model(), data, *ms.base, ms.q)[L];
    // Outward: along the body's y (the swing's support pose), + for the left legs.
    const double sign = (f.leg == Leg::kFrontLeft || f.leg == Leg::kRearLeft) ? 1.0 : -1.0;
    const Eigen::Vector3d body_x = mb.base->linear().col(0), body_y = mb.base->linear().col(1);
    const double off = sign * (pb - ps).dot(body_y);
    EXPECT_GE(off, -1e-6);
    EXPECT_LE(off, bulged.swing_max_bulge + 1e-6);
    EXPECT_NEAR((pb - ps).dot(body_x), 0.0, 1e-6);
    EXPECT_NEAR(pb.z(), ps.z(), 1e-6);
    if (off > 0.01) ++outward;
    // Both land on the foothold.
    const auto eb = tb.sample(f.touchdown_time);
    EXPECT_LT((spot_kinematics::FootPositions(model(), data, *eb.base, eb.q)[L] -
               spot_kinematics::FootTargetFromContact(model(), f.contact)).norm(), 1e-6);
  }
  EXPECT_GT(outward, 0);
  EXPECT_EQ(st.ik_fallbacks, 0);
}

}  // namespace
}  // namespace spot_control

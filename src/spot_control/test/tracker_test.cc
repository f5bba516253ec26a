// TrajectoryTracker: zero-order hold at its rate, the reference through, gains per joint,
// feed-forward at the estimated orientation.
#include <gtest/gtest.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include "spot_control/feedforward.h"
#include "spot_control/gait_trajectory.h"
#include "spot_control/tracker.h"
#include "test_util.h"

namespace spot_control {
namespace {

using test::model;

JointTrajectory OneStep() {
  const auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(1, 0.15),
                                            test::FlatKinematicsTerrain());
  EXPECT_TRUE(g.is_success()) << g.message;
  return TrajectoryFromGait(model(), g.stances);
}

SensorData standing(const JointTrajectory& traj, double t) {
  SensorData s;
  s.time = t;
  s.q = traj.q.front();
  s.imu.linear_acceleration = traj.base.front().linear().transpose() * Eigen::Vector3d(0, 0, 9.81);
  s.foot_contact = {true, true, true, true};
  return s;
}

TEST(Tracker, HoldsTheCommandBetweenUpdatesAndPassesTheReferenceThrough) {
  const JointTrajectory traj = OneStep();
  TrackerOptions o;
  o.rate = 100.0;  // every 10 ms
  o.posture.enabled = false;
  o.feedforward = false;
  o.kp = 1234.0;
  o.kd = 56.0;
  TrajectoryTracker tr(model(), traj, o);
  tr.reset(traj.base.front(), standing(traj, 0.0));
  const double t0 = traj.start_time() + 1.0;  // inside the first shift: the reference moves
  Vector12d last = Vector12d::Zero();
  int changes = 0;
  for (int k = 0; k < 50; ++k) {  // 100 ms of 2 ms samples
    const double t = k * 0.002;
    const JointCommand& c = tr.update(standing(traj, t), t0 + t);
    EXPECT_EQ(c.kp, Vector12d::Constant(1234.0));
    EXPECT_EQ(c.kd, Vector12d::Constant(56.0));
    if (k % 5 == 0) {  // an update: the reference at that time, exactly
      EXPECT_LT((c.q - traj.sample(t0 + t).q).norm(), 1e-12) << k;
      EXPECT_LT((c.v - traj.sample(t0 + t).v).norm(), 1e-12) << k;
      EXPECT_TRUE(c.tau_ff.isZero());
    } else {
      EXPECT_EQ(c.q, last) << k;  // held
    }
    if (k > 0 && c.q != last) ++changes;
    last = c.q;
  }
  EXPECT_EQ(changes, 9);
}

TEST(Tracker, HoldAtTheStartAndFeedforwardAtTheEstimatedOrientation) {
  const JointTrajectory traj = OneStep();
  TrackerOptions o;
  TrajectoryTracker tr(model(), traj, o);
  tr.reset(traj.base.front(), standing(traj, 0.0));
  const JointCommand& c = tr.update(standing(traj, 0.0), 5.0, /*hold=*/true);
  EXPECT_EQ(c.q, traj.q.front());
  EXPECT_TRUE(c.v.isZero());
  const TrajectorySample s0 = traj.sample(traj.start_time());
  const Vector12d ff = FeedforwardTorque(model(), tr.estimate().pose, traj.q.front(),
                                         &*s0.contact_force, 9.81);
  EXPECT_LT((c.tau_ff - ff).norm(), 1e-9);
  EXPECT_GT(c.tau_ff.norm(), 10.0);  // the legs hold 50 kg: not zero
}

TEST(Tracker, RejectsBadOptions) {
  const JointTrajectory traj = OneStep();
  TrackerOptions o;
  o.rate = 0.0;
  EXPECT_THROW(TrajectoryTracker(model(), traj, o), std::invalid_argument);
  o = TrackerOptions();
  o.kd = -1.0;
  EXPECT_THROW(TrajectoryTracker(model(), traj, o), std::invalid_argument);
}

/// The tracker's MPC option: solves at mpc_rate on the estimate, its first forces (zero on a
/// foot the estimator has not in stance) go into tau_ff = FeedforwardTorque(...) in place of
/// the reference's, and they carry the robot.
TEST(TrackerMpc, FeedsTheMpcForcesForward) {
  const JointTrajectory traj = OneStep();
  TrackerOptions o;
  o.mpc = true;
  o.mpc_rate = 50.0;
  o.posture.enabled = false;
  TrajectoryTracker tr(model(), traj, o);
  SensorData s;
  s.q = traj.q.front();
  s.imu.linear_acceleration = traj.base.front().linear().transpose() * Eigen::Vector3d(0, 0, 9.81);
  s.foot_contact = {true, true, true, true};
  tr.reset(traj.base.front(), s);
  const double t0 = traj.start_time();
  for (int k = 0; k < 50; ++k) {  // 100 ms of 2 ms samples, standing at the first knot
    s.time = k * 0.002;
    const JointCommand& c = tr.update(s, t0 + s.time);
    ASSERT_TRUE(tr.mpc_forces().has_value()) << k;
    const auto& f = *tr.mpc_forces();
    const Vector12d expected = FeedforwardTorque(model(), tr.estimate().pose, s.q, &f, o.gravity);
    EXPECT_LT((c.tau_ff - expected).lpNorm<Eigen::Infinity>(), 1e-9) << k;
    Eigen::Vector3d total = Eigen::Vector3d::Zero();
    for (const auto& fi : f) total += fi;
    EXPECT_NEAR(total.z(), model().total_mass * o.gravity, 0.1 * model().total_mass * o.gravity) << k;
    EXPECT_LT(total.head<2>().norm(), 30.0) << k;
  }
  EXPECT_EQ(tr.mpc_stats().solves, 5);  // every 20 ms of the robot's clock
  EXPECT_EQ(tr.mpc_stats().failures, 0);
  // Without the option: no MPC, the reference's forces.
  TrackerOptions plain = o;
  plain.mpc = false;
  TrajectoryTracker tp(model(), traj, plain);
  tp.reset(traj.base.front(), s);
  (void)tp.update(s, t0);
  EXPECT_FALSE(tp.mpc_forces().has_value());
  EXPECT_EQ(tp.mpc_stats().solves, 0);
}

}  // namespace
}  // namespace spot_control

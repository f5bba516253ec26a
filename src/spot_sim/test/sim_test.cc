// Closed-loop checks of the issue: standing, one step, a foot off a stone, the paper's 32 Hz.
#include <cstdio>

#include <gtest/gtest.h>
#include <spot_kinematics/gait.h>

#include <spot_control/gait_trajectory.h>
#include "spot_sim/runner.h"
#include "spot_sim/simulator.h"
#include "test_util.h"

namespace spot_sim {
namespace {

using test::model;

/// Crawl gait on flat ground (spot_kinematics::BuildGait) for a straight plan.
std::vector<spot_kinematics::Stance> FlatGait(int n_steps, double step) {
  const auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(n_steps, step),
                                            test::FlatKinematicsTerrain());
  EXPECT_TRUE(g.is_success()) << g.message;
  return g.stances;
}

double MaxBaseDrift(const RunResult& r) {
  double d = 0.0;
  for (const auto& row : r.log) {
    d = std::max(d, (row.base.translation() - r.log.front().base.translation()).norm());
  }
  return d;
}

double MaxFootDrift(const RunResult& r) {
  double d = 0.0;
  for (const auto& row : r.log) {
    for (int l = 0; l < 4; ++l) d = std::max(d, (row.feet[l] - r.log.front().feet[l]).norm());
  }
  return d;
}

// Issue check "Standing": Spot under PD holds its nominal stance 5 s without drifting > 1 cm.
TEST(Sim, StandingHoldsNominalStanceFiveSeconds) {
  Simulator sim({test::square("ground", -1.5, 2.0, -1.0, 1.0)});
  GaitTrajectoryOptions go;
  go.initial_hold = 0.0;
  go.final_hold = 5.0;
  const JointTrajectory traj = TrajectoryFromGait(model(), FlatGait(0, 0.15), go);
  const RunResult r = RunTrajectory(sim, traj);
  ASSERT_TRUE(r.is_success()) << r.failure_reason;
  EXPECT_NEAR(r.log.back().t - r.log.front().t, 5.0, 0.011);
  EXPECT_LT(MaxBaseDrift(r), 0.01);
  EXPECT_LT(MaxFootDrift(r), 0.01);
  EXPECT_LT(r.max_height_error, 0.01);  // the PD sag without feed-forward: ~4 mm measured
  EXPECT_LT(r.max_roll_pitch, 0.02);
  for (const auto& row : r.log) {
    EXPECT_TRUE(row.contact[0] && row.contact[1] && row.contact[2] && row.contact[3]) << row.t;
  }
  // No chatter: standing torques far below the effort limits (the explicit PD hits +-45 N m).
  EXPECT_LT(r.max_torque_ratio, 0.6);
}

// Issue check "One step": a single step executes with landing error <= 2 cm.
TEST(Sim, OneStepLandsWithinTwoCentimetres) {
  Simulator sim({test::square("ground", -1.5, 2.0, -1.0, 1.0)});
  const auto stances = FlatGait(1, 0.15);
  const JointTrajectory traj = TrajectoryFromGait(model(), stances);
  ASSERT_GE(traj.footholds.size(), 1u);
  const RunResult r = RunTrajectory(sim, traj);
  ASSERT_TRUE(r.is_success()) << r.failure_reason;
  ASSERT_EQ(r.footholds.size(), traj.footholds.size());
  const FootholdResult& f = r.footholds.front();
  EXPECT_EQ(f.leg, Leg::kFrontLeft);
  EXPECT_NEAR(f.planned.x(), 0.45, 1e-12);
  EXPECT_LE(f.error, 0.02);
  // With the posture feedback (default) the landed, still unloaded foot may hover 2-4 mm
  // 0.1 s after touchdown (known issue, README); without it the foot is in contact then.
  EXPECT_LT(f.actual.z(), 0.005);
  {
    spot_control::TrackerOptions no_posture;
    no_posture.posture.enabled = false;
    const RunResult r0 = RunTrajectory(sim, traj, {}, no_posture);
    ASSERT_TRUE(r0.is_success()) << r0.failure_reason;
    EXPECT_TRUE(r0.footholds.front().in_contact);
    EXPECT_LE(r0.footholds.front().error, 0.02);
  }
  ASSERT_TRUE(f.touchdown_time.has_value());  // the foot left the ground and came back
  EXPECT_NEAR(*f.touchdown_time, f.planned_time, 0.1);
  EXPECT_TRUE(r.final_stance_reached);
}

// Without the feed-forward (the paper's plain PD) the step still lands <= 2 cm.
TEST(Sim, OneStepWithoutFeedforward) {
  Simulator sim({test::square("ground", -1.5, 2.0, -1.0, 1.0)});
  const JointTrajectory traj = TrajectoryFromGait(model(), FlatGait(1, 0.15));
  spot_control::TrackerOptions no_ff;
  no_ff.feedforward = false;
  const RunResult r = RunTrajectory(sim, traj, {}, no_ff);
  ASSERT_TRUE(r.is_success()) << r.failure_reason;
  EXPECT_LE(r.max_landing_error, 0.02);
}

// Issue check "Failure is detected": the front-left foot is planned onto x = 0.50, but the start
// stone ends at x = 0.42 and the next one starts at x = 0.75: the foot steps into the pit.
TEST(Sim, FootOffTheStoneFallsAndTheTimeIsReported) {
  Simulator sim({test::square("start", -1.5, 0.42, -1.0, 1.0), test::square("far", 0.75, 2.0, -1.0, 1.0)});
  const JointTrajectory traj = TrajectoryFromGait(model(), FlatGait(1, 0.20));
  ASSERT_GE(traj.footholds.size(), 1u);
  ASSERT_EQ(traj.footholds[0].leg, Leg::kFrontLeft);
  const double touchdown = traj.footholds[0].touchdown_time;
  const RunResult r = RunTrajectory(sim, traj);
  EXPECT_EQ(r.status, RunStatus::kFell) << r.failure_reason;
  ASSERT_TRUE(r.fall_time.has_value());
  // The foot finds no stone at touchdown (it hangs over the pit, the leg fully planned), and
  // Spot tips over once the final body shift puts weight on it: after the swing started, within
  // 2 s of the planned touchdown.
  const double swing_start = touchdown - GaitTrajectoryOptions{}.swing_duration;
  EXPECT_GT(*r.fall_time, swing_start);
  EXPECT_LT(*r.fall_time, touchdown + 2.0);
  EXPECT_FALSE(r.failure_reason.empty());
  std::printf("fall at %.3f s (touchdown planned %.3f s): %s\n", *r.fall_time, touchdown,
              r.failure_reason.c_str());
  ASSERT_GE(r.footholds.size(), 1u);  // measured before the fall stopped the run
  EXPECT_FALSE(r.footholds[0].in_contact);
  EXPECT_EQ(r.footholds[0].stone, -1);
  EXPECT_EQ(r.footholds[0].planned_stone, -1);
  EXPECT_FALSE(r.final_stance_reached);
  // The run stopped post_failure_time after the fall.
  EXPECT_NEAR(r.log.back().t, *r.fall_time + RunOptions{}.post_failure_time, 0.02);
}

// The same gait on stones that carry the foot arrives (so the test above fails for the pit).
TEST(Sim, FootOnTheNextStoneArrives) {
  Simulator sim({test::square("start", -1.5, 0.42, -1.0, 1.0), test::square("next", 0.47, 2.0, -1.0, 1.0)});
  const JointTrajectory traj = TrajectoryFromGait(model(), FlatGait(1, 0.20));
  const RunResult r = RunTrajectory(sim, traj);
  ASSERT_TRUE(r.is_success()) << r.failure_reason;
  ASSERT_EQ(r.footholds.size(), traj.footholds.size());
  // Front left onto "next" (x-y inside it: see OneStepLandsWithinTwoCentimetres on the hover).
  EXPECT_TRUE(sim.stones()[1].Contains(r.footholds[0].actual.head<2>(), 0.0));
  EXPECT_EQ(r.footholds[0].planned_stone, 1);
  EXPECT_LE(r.max_landing_error, 0.02);
}

// The paper's PD "tracks the positions and velocities at 32 Hz": references held for 1/32 s.
TEST(Sim, ReferencesAtThirtyTwoHertzStillStand) {
  Simulator sim({test::square("ground", -1.5, 2.0, -1.0, 1.0)});
  GaitTrajectoryOptions go;
  go.final_hold = 1.0;
  const JointTrajectory traj = TrajectoryFromGait(model(), FlatGait(0, 0.15), go);
  spot_control::TrackerOptions to;
  to.rate = 32.0;
  const RunResult r = RunTrajectory(sim, traj, {}, to);
  ASSERT_TRUE(r.is_success()) << r.failure_reason;
  EXPECT_LT(MaxBaseDrift(r), 0.01);
}

TEST(Sim, RejectsBadOptionsAndReferences) {
  SimOptions so;
  so.world.time_step = 0.0;
  EXPECT_THROW(Simulator({test::square("g", 0, 1, 0, 1)}, so), std::invalid_argument);
  so = SimOptions();
  so.servo.command_latency = -1.0;
  EXPECT_THROW(Simulator({test::square("g", 0, 1, 0, 1)}, so), std::invalid_argument);
  so = SimOptions();
  so.sensors.gyro_noise = -1.0;
  EXPECT_THROW(Simulator({test::square("g", 0, 1, 0, 1)}, so), std::invalid_argument);
  Simulator sim({test::square("g", 0, 1, 0, 1)});
  spot_control::JointCommand bad;
  bad.q(3) = std::nan("");
  EXPECT_THROW(sim.SetCommand(bad), std::invalid_argument);
  bad = spot_control::JointCommand();
  bad.kd(0) = -1.0;
  EXPECT_THROW(sim.SetCommand(bad), std::invalid_argument);
  JointTrajectory t;  // no knots
  EXPECT_THROW((void)RunTrajectory(sim, t), std::invalid_argument);
  t.t = {0.0};
  t.q = {Vector12d::Zero()};
  t.v = {Vector12d::Zero()};
  EXPECT_THROW((void)RunTrajectory(sim, t), std::invalid_argument);  // no start base pose
}

}  // namespace
}  // namespace spot_sim

namespace spot_sim {
namespace {

// Issue check "Multi-step walk": a crawl of 6 front steps (and the hind steps spot_kinematics
// adds) over two rows of 0.3 m stepping stones with 0.08 m gaps arrives, every foot within 3 cm
// of its planned foothold and on its stone.
//
//   start platform      s0   s2   s4   goal
//   x in [-0.9, 0.42]  [0.46,0.76] ...        (rows y in [0.04, 0.34] and [-0.34, -0.04])
TEST(Sim, SixStepStoneWalkArrivesWithin3cm) {
  std::vector<terrain_io::Stone> stones = {test::square("start", -0.9, 0.42, -0.34, 0.34)};
  spot_kinematics::Terrain kt;
  auto add = [&](const std::string& name, double x0, double x1, double y0, double y1) {
    stones.push_back(test::square(name, x0, x1, y0, y1));
    kt.stones.push_back({name, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, 0.0});
  };
  add("start", -0.9, 0.42, -0.34, 0.34);
  for (int c = 0; c < 3; ++c) {
    const double x0 = 0.50 + 0.38 * c;
    add("r" + std::to_string(c), x0, x0 + 0.3, -0.34, -0.04);
    add("l" + std::to_string(c), x0, x0 + 0.3, 0.04, 0.34);
  }
  add("goal", 1.64, 2.4, -0.34, 0.34);
  stones.erase(stones.begin());  // added twice (simulator and gait terrain share add())
  // Front feet from x = 0.3 onto the stone centres x = 0.65, 1.03, 1.41, left first.
  spot_kinematics::PairPlan plan;
  plan.status = "optimal";
  spot_kinematics::PlanStep s;
  s.left = Eigen::Vector3d(0.3, 0.17, 0.0);
  s.right = Eigen::Vector3d(0.3, -0.17, 0.0);
  s.left_stone = s.right_stone = "start";
  plan.steps.push_back(s);
  for (int c = 0; c < 3; ++c) {
    const double x = 0.65 + 0.38 * c;
    s.left.x() = x;
    s.left_stone = "l" + std::to_string(c);
    s.moved = spot_kinematics::Side::kLeft;
    plan.steps.push_back(s);
    s.right.x() = x;
    s.right_stone = "r" + std::to_string(c);
    s.moved = spot_kinematics::Side::kRight;
    plan.steps.push_back(s);
  }
  const auto gait = spot_kinematics::BuildGait(model(), plan, kt);
  ASSERT_TRUE(gait.is_success()) << gait.message;
  GaitTrajectoryStats stats;
  const JointTrajectory traj = TrajectoryFromGait(model(), gait.stances, {}, &stats);
  ASSERT_GE(traj.footholds.size(), 6u);
  Simulator sim(stones);
  const RunResult r = RunTrajectory(sim, traj);
  ASSERT_TRUE(r.is_success()) << r.failure_reason << " at t = " << r.failure_time.value_or(-1);
  ASSERT_EQ(r.footholds.size(), traj.footholds.size());
  for (const FootholdResult& f : r.footholds) {
    EXPECT_LE(f.error, 0.03) << spot_kinematics::LegName(f.leg) << " stance " << f.stance_index;
    // On the planned stone (in x-y: 0.1 s after touchdown the foot may still hover ~2 mm).
    ASSERT_GE(f.planned_stone, 0);
    EXPECT_TRUE(stones[static_cast<std::size_t>(f.planned_stone)].Contains(f.actual.head<2>(), 0.0))
        << spot_kinematics::LegName(f.leg) << " stance " << f.stance_index;
    EXPECT_LT(f.actual.z(), 0.01);
  }
  EXPECT_GE(stats.min_support_com_margin, 0.03);
  std::printf("%zu footholds, max landing error %.4f m, %.1f s simulated, rtf %.1f (wall)\n",
              r.footholds.size(), r.max_landing_error, r.sim_time, r.real_time_factor);
}

}  // namespace
}  // namespace spot_sim

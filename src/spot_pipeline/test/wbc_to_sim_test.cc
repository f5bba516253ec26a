// spot_wbc's dense trajectory -> spot_control::JointTrajectory.
#include <random>

#include <gtest/gtest.h>

#include <footstep_planner/plan_file.h>
#include <footstep_planner/planner.h>
#include <spot_wbc/gait_input.h>

#include "spot_pipeline/pipeline.h"
#include "spot_pipeline/wbc_to_sim.h"
#include "test_terrain.h"

namespace {

using spot_kinematics::Leg;

// Two steps of 3 knots (t = 0, 0.5, 1 within each), steps starting at 0 and 1 s.
spot_wbc::GaitPlanResult SyntheticPlan() {
  spot_wbc::GaitPlanResult plan;
  for (int k = 0; k < 2; ++k) {
    spot_wbc::StepSpec spec;
    spec.swing = k == 0 ? Leg::kFrontLeft : Leg::kRearRight;
    for (int l = 0; l < 4; ++l) {
      spec.start.feet[static_cast<std::size_t>(l)] = Eigen::Vector3d(l, k, 0);
      spec.end.feet[static_cast<std::size_t>(l)] = Eigen::Vector3d(l, k, 0);
    }
    spec.end.feet[static_cast<std::size_t>(spec.swing)] = Eigen::Vector3d(10 + k, 20 + k, 0.1 * k);
    spot_wbc::StepResult r;
    r.status = spot_wbc::StepStatus::kSuccess;
    r.solution.h = {0.5, 0.5};
    for (int n = 0; n < 3; ++n) {
      spot_wbc::KnotState kn;
      kn.t = 0.5 * n;
      for (int l = 0; l < 4; ++l) {
        kn.force[static_cast<std::size_t>(l)] = Eigen::Vector3d(k, n, 100.0 * (l + 1) + 10.0 * n);
        kn.contact[static_cast<std::size_t>(l)] = !(n == 1 && l == static_cast<int>(spec.swing));
      }
      r.solution.knots.push_back(kn);
    }
    plan.specs.push_back(spec);
    plan.steps.push_back(r);
    plan.step_start.push_back(k);
  }
  return plan;
}

std::vector<spot_wbc::DenseSample> RandomDense(int count, double rate) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<spot_wbc::DenseSample> dense;
  for (int j = 0; j < count; ++j) {
    spot_wbc::DenseSample s;
    s.t = j / rate;
    s.position = Eigen::Vector3d(u(rng), u(rng), 0.5 + u(rng));
    s.orientation = Eigen::Quaterniond(1.0, 0.1 * u(rng), 0.1 * u(rng), 0.3 * u(rng)).normalized();
    for (int i = 0; i < 12; ++i) s.joints[i] = u(rng);
    for (int i = 0; i < 18; ++i) s.v[i] = u(rng);
    dense.push_back(s);
  }
  return dense;
}

void ExpectSamplesPreserved(const std::vector<spot_wbc::DenseSample>& dense,
                            const spot_control::JointTrajectory& traj) {
  ASSERT_EQ(traj.size(), dense.size());
  ASSERT_EQ(traj.q.size(), dense.size());
  ASSERT_EQ(traj.v.size(), dense.size());
  ASSERT_EQ(traj.base.size(), dense.size());
  for (std::size_t j = 0; j < dense.size(); ++j) {
    ASSERT_EQ(traj.t[j], dense[j].t) << j;  // exact
    for (int i = 0; i < 12; ++i) {
      ASSERT_EQ(traj.q[j][i], dense[j].joints[i]) << j << " " << i;   // exact
      ASSERT_EQ(traj.v[j][i], dense[j].v[6 + i]) << j << " " << i;    // exact
    }
    ASSERT_EQ(traj.base[j].translation(), dense[j].position) << j;    // exact
    const Eigen::Quaterniond q(traj.base[j].linear());
    ASSERT_NEAR(q.angularDistance(dense[j].orientation), 0.0, 1e-12) << j;
  }
  EXPECT_NO_THROW(traj.validate());
}

TEST(WbcToSim, PreservesSamplesExactly) {
  const auto plan = SyntheticPlan();
  const auto dense = RandomDense(21, 10.0);  // t = 0, 0.1, ..., 2.0
  const auto traj = spot_pipeline::JointTrajectoryFromWbc(plan, dense);
  ExpectSamplesPreserved(dense, traj);
}

// hold_last_forces: over each step's last interval (and at its last knot) the forces of knot
// N-2; elsewhere unchanged.
TEST(WbcToSim, HoldLastForcesUsesKnotNMinus2OverTheLastInterval) {
  const auto plan = SyntheticPlan();
  const auto dense = RandomDense(21, 10.0);
  const auto lin = spot_pipeline::JointTrajectoryFromWbc(plan, dense, false);
  const auto hold = spot_pipeline::JointTrajectoryFromWbc(plan, dense, true);
  ASSERT_EQ(hold.contact_force.size(), dense.size());
  for (std::size_t l = 0; l < 4; ++l) {
    const double fz1 = 100.0 * static_cast<double>(l + 1) + 10.0;  // knot 1 (= N-2)
    // t = 0.2 (first interval): linear in both.
    EXPECT_NEAR(hold.contact_force[2][l].z(), lin.contact_force[2][l].z(), 1e-12);
    // t = 0.7 (step 0's last interval): knot 1's forces, not the interpolation (fz1 + 4).
    EXPECT_NEAR(hold.contact_force[7][l].z(), fz1, 1e-9);
    EXPECT_NEAR(hold.contact_force[7][l].y(), 1.0, 1e-12);
    EXPECT_NEAR(lin.contact_force[7][l].z(), fz1 + 4.0, 1e-9);
    // t = 1.0: step 1's knot 0, unchanged; t = 2.0: the trajectory's end keeps knot 1's forces.
    EXPECT_NEAR(hold.contact_force[10][l].z(), lin.contact_force[10][l].z(), 1e-12);
    EXPECT_NEAR(hold.contact_force[20][l].z(), fz1, 1e-9);
    EXPECT_NEAR(hold.contact_force[20][l].x(), 1.0, 1e-12);
  }
}

TEST(WbcToSim, ForcesContactsFootholds) {
  const auto plan = SyntheticPlan();
  const auto dense = RandomDense(21, 10.0);
  const auto traj = spot_pipeline::JointTrajectoryFromWbc(plan, dense);
  ASSERT_EQ(traj.contact_force.size(), dense.size());
  ASSERT_EQ(traj.in_contact.size(), dense.size());
  // t = 0.2: step 0, between knots 0 and 1 (a = 0.4): fz = 100 (l+1) + 4, fy = 0.4.
  EXPECT_NEAR(traj.contact_force[2][1].z(), 204.0, 1e-9);
  EXPECT_NEAR(traj.contact_force[2][1].y(), 0.4, 1e-9);
  EXPECT_NEAR(traj.contact_force[2][1].x(), 0.0, 1e-12);
  // t = 0.6: knot 1 of step 0 is at or before: the swing foot (front_left) is in the air.
  EXPECT_FALSE(traj.in_contact[6][0]);
  EXPECT_TRUE(traj.in_contact[6][1]);
  // t = 1.0: the junction belongs to step 1 (knot 0): all feet in contact, forces of step 1.
  EXPECT_TRUE(traj.in_contact[10][0]);
  EXPECT_NEAR(traj.contact_force[10][0].x(), 1.0, 1e-12);
  // t = 1.7: step 1, knot 1 at or before: rear_right in the air.
  EXPECT_FALSE(traj.in_contact[17][3]);
  // t = 2.0: last knot of step 1.
  EXPECT_NEAR(traj.contact_force[20][2].z(), 320.0, 1e-9);
  ASSERT_EQ(traj.footholds.size(), 2u);
  EXPECT_EQ(traj.footholds[0].leg, Leg::kFrontLeft);
  EXPECT_DOUBLE_EQ(traj.footholds[0].touchdown_time, 1.0);
  EXPECT_EQ(traj.footholds[0].contact, Eigen::Vector3d(10, 20, 0));
  EXPECT_EQ(traj.footholds[0].stance_index, 1);
  EXPECT_EQ(traj.footholds[1].leg, Leg::kRearRight);
  EXPECT_DOUBLE_EQ(traj.footholds[1].touchdown_time, 2.0);
  ASSERT_TRUE(traj.final_feet.has_value());
  EXPECT_EQ((*traj.final_feet)[3], Eigen::Vector3d(11, 21, 0.1));
}

TEST(WbcToSim, RejectsEmptyInput) {
  const auto plan = SyntheticPlan();
  EXPECT_THROW((void)spot_pipeline::JointTrajectoryFromWbc(plan, {}), std::invalid_argument);
  spot_wbc::GaitPlanResult empty;
  EXPECT_THROW((void)spot_pipeline::JointTrajectoryFromWbc(empty, RandomDense(3, 10.0)),
               std::invalid_argument);
}

// One real WBC step (the first of the small grid's gait, ~1.5 s of Ipopt), resampled at 1 kHz.
TEST(WbcToSim, RealWbcStepPreservedExactly) {
  const terrain_io::Terrain terrain = spot_pipeline_test::SmallGrid();
  const auto popt = spot_pipeline::RecommendedPlannerOptions();
  const auto plan = footstep_planner::PlanFootsteps(terrain, popt);
  ASSERT_TRUE(plan.is_success());
  spot_kinematics::Terrain kt;
  for (const auto& s : terrain.stones) kt.stones.push_back({s.name(), s.vertices(), s.z()});
  const auto pair = spot_kinematics::ParsePlan(footstep_planner::PlanToJson(plan, terrain, popt), &kt);
  const auto model = spot_kinematics::LoadDefaultModel();
  const auto gait = spot_kinematics::BuildGait(model, pair, kt);
  ASSERT_TRUE(gait.is_success()) << gait.message;
  const auto specs = spot_wbc::StepsFromStances(gait.stances);
  ASSERT_FALSE(specs.empty());
  // The first step whose end states spot_wbc accepts: failed end-state checks cost no Ipopt
  // run ("not_run"); at most two Ipopt solves. (2026-12-12: spot_kinematics' support poses may
  // turn, and the first steps of this gait violate spot_wbc's 0.1 rad orientation bound at
  // their ends: "end_state:orientation".)
  spot_wbc::GaitPlanResult wbc;
  spot_wbc::StepSpec spec;
  int solves = 0;
  for (const auto& candidate : specs) {
    wbc = spot_wbc::PlanGaitTrajectory(model, {candidate}, spot_wbc::WbcOptions{});
    spec = candidate;
    if (wbc.all_success()) break;
    if (wbc.steps.front().ipopt_status != "not_run" && ++solves >= 2) break;
  }
  ASSERT_TRUE(wbc.all_success()) << wbc.steps.front().message();
  const auto dense = spot_wbc::ResampleTrajectory(wbc, 1000.0);
  const auto traj = spot_pipeline::JointTrajectoryFromWbc(wbc, dense);
  ExpectSamplesPreserved(dense, traj);
  ASSERT_EQ(traj.footholds.size(), 1u);
  EXPECT_EQ(traj.footholds[0].leg, spec.swing);
  EXPECT_NEAR(traj.footholds[0].touchdown_time, wbc.duration(), 1e-12);
  EXPECT_EQ(traj.footholds[0].contact, spec.end.feet[static_cast<std::size_t>(spec.swing)]);
  // The knots' forces hold the robot: sum of fz ~ m g at the first sample (static start).
  double fz = 0;
  for (const auto& f : traj.contact_force.front()) fz += f.z();
  EXPECT_NEAR(fz, model.total_mass * 9.81, 0.2 * model.total_mass * 9.81);
}

}  // namespace

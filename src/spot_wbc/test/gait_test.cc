// A whole gait: parsing gait.json, every step solved, continuity across steps, monotone time,
// and the dense 1 kHz resampling.
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <sstream>

#include "spot_wbc/gait_input.h"
#include "spot_wbc/trajectory.h"
#include "test_util.h"

namespace spot_wbc {
namespace {

std::string data(const std::string& name) { return std::string(SPOT_WBC_TEST_DATA) + "/" + name; }

TEST(GaitInput, ParsesSpotGaitOutput) {
  const auto stances = spot_kinematics::LoadGait(data("gait_terrain.json"));
  ASSERT_EQ(stances.size(), 31u);
  EXPECT_FALSE(stances[0].swing.has_value());
  EXPECT_EQ(*stances[1].swing, Leg::kFrontLeft);
  const auto steps = StepsFromStances(stances);
  ASSERT_EQ(steps.size(), 30u);
  EXPECT_EQ(steps[3].swing, Leg::kRearLeft);
  EXPECT_LT((steps[3].start.q - stances[3].q).norm(), 1e-15);
  EXPECT_TRUE(steps[3].end.support_body.has_value());
}

TEST(GaitInput, RejectsMalformedInput) {
  using spot_kinematics::InputError;
  EXPECT_THROW((void)spot_kinematics::LoadGait(data("gait_malformed.json")), InputError);
  EXPECT_THROW((void)spot_kinematics::LoadGait(data("does_not_exist.json")), InputError);
  try {
    (void)spot_kinematics::LoadGait(data("gait_bad_q.json"));
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/stances/2/q"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gait_bad_q.json"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)spot_kinematics::ParseGait(R"({"status": "unreachable", "stances": []})"), InputError);
  EXPECT_THROW((void)spot_kinematics::ParseGait(R"({"stances": [{"feet": {}}]})"), InputError);
}

TEST(GaitInput, OneStanceIsNoStep) {
  auto stances = spot_kinematics::LoadGait(data("gait_terrain.json"));
  stances.resize(1);
  EXPECT_THROW((void)StepsFromStances(stances), std::invalid_argument);
}

TEST(Gait, WholeGaitJoinsExactlyWithMonotoneTime) {
  const auto& model = test::SpotModel();
  // Flat terrain, one pair of front steps of 0.2 m and the hind steps that follow.
  const auto steps = test::StraightSteps(2, 0.2);
  ASSERT_GE(steps.size(), 3u);
  const WbcOptions o;
  int calls = 0;
  const GaitPlanResult plan = PlanGaitTrajectory(model, steps, o, [&](int k, int n, const StepResult&) {
    EXPECT_EQ(k, calls++);
    EXPECT_EQ(n, static_cast<int>(steps.size()));
  });
  ASSERT_EQ(plan.steps.size(), steps.size());
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    ASSERT_TRUE(plan.steps[k].is_success()) << "step " << k << ": " << plan.steps[k].message();
  }
  double t_prev = -1.0;
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const auto& knots = plan.steps[k].solution.knots;
    for (std::size_t n = 0; n < knots.size(); ++n) {
      const double t = plan.step_start[k] + knots[n].t;
      if (n == 0 && k > 0) {
        EXPECT_NEAR(t, t_prev, 1e-12);  // the junction knot is shared
      } else {
        EXPECT_GT(t, t_prev);
      }
      t_prev = t;
    }
    if (k + 1 < plan.steps.size()) {
      // No teleport: the next step starts exactly where this one ended.
      const KnotState& a = knots.back();
      const KnotState& b = plan.steps[k + 1].solution.knots.front();
      EXPECT_LT((a.joints - b.joints).cwiseAbs().maxCoeff(), 1e-6);
      EXPECT_LT((a.position - b.position).norm(), 1e-6);
      EXPECT_LT(a.orientation.angularDistance(b.orientation), 1e-6);
    }
  }
  // Dense resampling: interpolates the knots, 1 kHz, continuous.
  const auto dense = ResampleTrajectory(plan, 1000.0);
  EXPECT_EQ(dense.size(), static_cast<std::size_t>(std::floor(plan.duration() * 1000.0 + 1e-9)) + 1);
  for (std::size_t j = 1; j < dense.size(); ++j) {
    ASSERT_NEAR(dense[j].t - dense[j - 1].t, 1e-3, 1e-12);
    // 1 ms apart: joints move < 17.6 rad/s * 1 ms (velocity limit) plus interpolation slack.
    EXPECT_LT((dense[j].joints - dense[j - 1].joints).cwiseAbs().maxCoeff(), 0.03);
  }
  const auto& k1 = plan.steps[1].solution.knots[3];
  const double tk = plan.step_start[1] + k1.t;
  const auto j = static_cast<std::size_t>(std::lround(tk * 1000.0));
  // The nearest sample is within 0.5 ms of the knot.
  EXPECT_LT((dense[j].joints - k1.joints).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((dense.front().joints - steps.front().start.q).cwiseAbs().maxCoeff(), 1e-12);
  // The file text: sections present, the dense block as long as the samples.
  const std::string json = TrajectoryToJson(model, plan, o, dense, 1000.0);
  EXPECT_NE(json.find("\"format\": \"spot_wbc_trajectory\""), std::string::npos);
  EXPECT_NE(json.find("\"count\": " + std::to_string(dense.size())), std::string::npos);
}

TEST(Trajectory, HermiteResamplingHitsKnotsExactly) {
  // A synthetic two-step plan with known knots: the spline passes through every knot.
  GaitPlanResult plan;
  for (int k = 0; k < 2; ++k) {
    StepResult r;
    r.status = StepStatus::kSuccess;
    for (int n = 0; n < 5; ++n) {
      KnotState s;
      s.t = 0.25 * n;
      s.position = Eigen::Vector3d(k + 0.25 * n, 0.1 * n * n, 0.45);
      s.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.02 * n, Eigen::Vector3d::UnitZ()));
      s.joints.setConstant(0.1 * (k * 4 + n));
      r.solution.knots.push_back(s);
      if (n < 4) r.solution.h.push_back(0.25);
    }
    plan.steps.push_back(r);
    plan.step_start.push_back(1.0 * k);
    StepSpec sp;
    plan.specs.push_back(sp);
  }
  // make the junction consistent: step 1 starts where step 0 ends
  plan.steps[1].solution.knots[0] = plan.steps[0].solution.knots[4];
  plan.steps[1].solution.knots[0].t = 0.0;
  const auto dense = ResampleTrajectory(plan, 4.0);  // samples exactly at the knots
  ASSERT_EQ(dense.size(), 9u);
  for (int j = 0; j < 4; ++j) {
    EXPECT_LT((dense[static_cast<std::size_t>(j)].position - plan.steps[0].solution.knots[static_cast<std::size_t>(j)].position).norm(), 1e-12);
    EXPECT_LT((dense[static_cast<std::size_t>(j)].joints - plan.steps[0].solution.knots[static_cast<std::size_t>(j)].joints).norm(), 1e-12);
  }
  EXPECT_LT(dense[0].v.norm(), 1e-12);   // starts at rest
  EXPECT_LT(dense[8].v.norm(), 1e-12);   // ends at rest
  EXPECT_THROW((void)ResampleTrajectory(plan, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace spot_wbc
namespace spot_wbc {
TEST(Gait, TestFixtureIsACrawl) {
  // The hand-made flat gait used by the other tests: one foot swings per step, each front foot
  // once per front pair, each hind foot at least once (spot_kinematics' gait skips a hind step
  // when the hind foot can stay), never the same foot twice in a row.
  const auto steps = test::StraightSteps(2, 0.2);
  ASSERT_GE(steps.size(), 6u);
  ASSERT_LE(steps.size(), 8u);
  std::array<int, 4> count{};
  for (std::size_t k = 0; k < steps.size(); ++k) {
    ++count[static_cast<std::size_t>(spot_kinematics::LegIndex(steps[k].swing))];
    if (k > 0) {
      EXPECT_NE(steps[k].swing, steps[k - 1].swing);
    }
  }
  using spot_kinematics::Leg;
  EXPECT_EQ(count[spot_kinematics::LegIndex(Leg::kFrontLeft)], 2);
  EXPECT_EQ(count[spot_kinematics::LegIndex(Leg::kFrontRight)], 2);
  EXPECT_GE(count[spot_kinematics::LegIndex(Leg::kRearLeft)], 1);
  EXPECT_GE(count[spot_kinematics::LegIndex(Leg::kRearRight)], 1);
}
}  // namespace spot_wbc

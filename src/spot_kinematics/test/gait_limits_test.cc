// The planner limits under which the gait is validated (README.md, "Planner options for the
// pipeline"): random front-foot plans that satisfy them must all give a valid gait.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <random>

#include <gtest/gtest.h>

#include "gait_checks.h"
#include "random_plan.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

/// footstep_plan --step 0.4 --sprawl-x 0.3 --sprawl-y 0.4 --lr-margin 0.3 --heading +x
/// (min-separation needs no option: the margin keeps the front feet 0.3 m apart).
test::PlannerLimits PipelineLimits() {
  test::PlannerLimits lim;
  lim.step = 0.4;
  lim.sprawl_x = 0.3;
  lim.sprawl_y = 0.4;
  lim.lr_margin = 0.3;
  return lim;
}

/// Environment overrides for larger or other runs (README's table):
///   SPOT_GAIT_LIMIT_PLANS (default 300), SPOT_GAIT_LIMIT_STEPS (30), SPOT_GAIT_LIMIT_SEED (2024),
///   SPOT_GAIT_LIMITS="step,sprawl_x,sprawl_y,lr_margin" (default the pipeline's).
int EnvInt(const char* name, int fallback) {
  const char* env = std::getenv(name);
  return env != nullptr ? std::max(1, std::atoi(env)) : fallback;
}

test::PlannerLimits TestedLimits() {
  test::PlannerLimits lim = PipelineLimits();
  if (const char* env = std::getenv("SPOT_GAIT_LIMITS")) {
    if (std::sscanf(env, "%lf,%lf,%lf,%lf", &lim.step, &lim.sprawl_x, &lim.sprawl_y,
                    &lim.lr_margin) != 4) {
      ADD_FAILURE() << "SPOT_GAIT_LIMITS must be step,sprawl_x,sprawl_y,lr_margin, got " << env;
    }
  }
  return lim;
}

TEST(RandomPlan, SatisfiesTheLimits) {
  std::mt19937_64 rng(5);
  const test::PlannerLimits lim = PipelineLimits();
  for (int i = 0; i < 200; ++i) {
    const PairPlan p = test::RandomPlan(rng, lim, 30);
    ASSERT_EQ(p.steps.size(), 31u);
    for (std::size_t k = 0; k < p.steps.size(); ++k) {
      const PlanStep& s = p.steps[k];
      EXPECT_TRUE(test::StanceOk(s.left, s.right, lim)) << "plan " << i << " step " << k;
      if (k == 0) continue;
      const Eigen::Vector3d d = (s.left - p.steps[k - 1].left) + (s.right - p.steps[k - 1].right);
      EXPECT_LE(d.head<2>().cwiseAbs().maxCoeff(), lim.step + 1e-12);
      EXPECT_GE(d.head<2>().norm(), test::kMinStepLength - 1e-12);
      EXPECT_GE(d.x(), -1e-12);  // no backward step by default
      ASSERT_TRUE(s.moved.has_value());
    }
  }
}

// 30-step plans at the corners of the limits (half the steps at the full 0.4 m, a quarter of the
// lateral moves at +-0.4 m, runs of steps on one side): every gait is built and passes every check.
TEST(GaitLimits, RandomPlansWithinThePipelineLimitsGiveValidGaits) {
  const Model& m = test::SpotModel();
  const Terrain flat;  // no stones: flat ground at z = 0
  std::mt19937_64 rng(static_cast<std::uint64_t>(EnvInt("SPOT_GAIT_LIMIT_SEED", 2024)));
  const int n = EnvInt("SPOT_GAIT_LIMIT_PLANS", 300);
  const int steps = EnvInt("SPOT_GAIT_LIMIT_STEPS", 30);
  const test::PlannerLimits lim = TestedLimits();
  int not_built = 0, invalid = 0;
  for (int i = 0; i < n; ++i) {
    const PairPlan p = test::RandomPlan(rng, lim, steps);
    const GaitResult g = BuildGait(m, p, flat);
    if (!g.is_success()) {
      ++not_built;
      ADD_FAILURE() << "plan " << i << ": " << g.message;
      continue;
    }
    const auto valid = test::ValidGait(m, p, flat, g);
    if (!valid) {
      ++invalid;
      ADD_FAILURE() << "plan " << i << ": built but invalid: " << valid.message();
    }
  }
  EXPECT_EQ(not_built, 0) << "of " << n << " plans not built";
  EXPECT_EQ(invalid, 0) << "of " << n << " plans built but invalid";
  std::printf("limits %.2f %.2f %.2f %.2f: %d plans x %d steps: %d not built, %d invalid\n",
              lim.step, lim.sprawl_x, lim.sprawl_y, lim.lr_margin, n, steps, not_built, invalid);
}

// The gait does not depend on the direction of travel: the same plans turned and moved.
TEST(GaitLimits, RotatedPlansGiveValidGaits) {
  const Model& m = test::SpotModel();
  const Terrain flat;
  std::mt19937_64 rng(9);
  for (double yaw : {0.5, 1.5707963267948966, 3.141592653589793, -2.5}) {
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (int i = 0; i < 30; ++i) {
      PairPlan p = test::RandomPlan(rng, PipelineLimits(), 30);
      for (PlanStep& s : p.steps) {
        s.left = R * s.left + Eigen::Vector3d(1.0, 2.0, 0.0);
        s.right = R * s.right + Eigen::Vector3d(1.0, 2.0, 0.0);
      }
      const GaitResult g = BuildGait(m, p, flat);
      EXPECT_TRUE(test::ValidGait(m, p, flat, g)) << "yaw " << yaw << " plan " << i;
    }
  }
}

// Plans with terrain heights: the same limits on stones at random heights (+-0.1 m): the body
// height follows the mean foothold height and the checks still hold.
TEST(GaitLimits, HeightsAreFollowed) {
  const Model& m = test::SpotModel();
  const Terrain flat;
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> z(-0.1, 0.1);
  for (int i = 0; i < 40; ++i) {
    PairPlan p = test::RandomPlan(rng, PipelineLimits(), 20);
    // Each new foothold gets its own height (a stone of its own); unchanged feet keep theirs.
    for (std::size_t k = 1; k < p.steps.size(); ++k) {
      PlanStep& s = p.steps[k];
      const PlanStep& prev = p.steps[k - 1];
      if (*s.moved == Side::kLeft) {
        s.left.z() = z(rng);
        s.right.z() = prev.right.z();
      } else {
        s.right.z() = z(rng);
        s.left.z() = prev.left.z();
      }
    }
    const GaitResult g = BuildGait(m, p, flat);
    EXPECT_TRUE(test::ValidGait(m, p, flat, g)) << "plan " << i;
  }
}

}  // namespace
}  // namespace spot_kinematics

#include <cstdlib>
#include <regex>

#include <gtest/gtest.h>

#include "spot_kinematics/body_pose.h"
#include "spot_kinematics/data.h"
#include "spot_kinematics/gait.h"
#include "spot_kinematics/kinematics.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

using test::spotModel;
const std::string kData = SPOT_KINEMATICS_TEST_DATA;

TEST(BodyPose, MeanHeightAndYaw) {
  // A 0.6 x 0.34 rectangle turned by 0.7 rad around (1, 2), on ground at z = 0.1.
  const double yaw = 0.7;
  const Eigen::Rotation2Dd R(yaw);
  std::array<Eigen::Vector3d, 4> f;
  const double sx[4] = {1, 1, -1, -1}, sy[4] = {1, -1, 1, -1};
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector2d p = Eigen::Vector2d(1, 2) + R * Eigen::Vector2d(0.3 * sx[l], 0.17 * sy[l]);
    f[l] = Eigen::Vector3d(p.x(), p.y(), 0.1);
  }
  f[0].x() += 0.1;  // one foot ahead: x-y mean moves by 0.1 / 4
  const BodyPose b = bodyPoseFromFootholds(f);
  EXPECT_NEAR(b.xyz.x(), 1.0 + 0.025, 1e-12);
  EXPECT_NEAR(b.xyz.y(), 2.0, 1e-12);
  EXPECT_NEAR(b.xyz.z(), 0.1 + 0.45, 1e-12);
  EXPECT_NEAR(b.yaw, std::atan2((f[0] + f[1] - f[2] - f[3]).y(), (f[0] + f[1] - f[2] - f[3]).x()),
              1e-12);
  EXPECT_NEAR(b.yaw, yaw, 0.1);
}

class GaitFromPlan : public ::testing::Test {
 protected:
  void SetUp() override {
    terrain_ = loadTerrain(kData + "/terrain.json");
    plan_ = loadPlan(kData + "/plan.json", &terrain_);
    gait_ = buildGait(spotModel(), plan_, terrain_);
  }
  Terrain terrain_;
  PairPlan plan_;
  GaitResult gait_;
};

TEST_F(GaitFromPlan, BuildsAndEveryPlanFootholdIsUsed) {
  ASSERT_TRUE(gait_.is_success()) << gait_.message;
  // steps[0] + 16 front steps, and hind steps for most of them.
  EXPECT_GE(gait_.stances.size(), plan_.steps.size() + 10);
  EXPECT_LE(gait_.hind_steps_skipped, 4);
  std::size_t k = 1;
  for (std::size_t i = 1; i < plan_.steps.size(); ++i) {  // front feet follow the plan in order
    while (k < gait_.stances.size() && !isFrontLeg(*gait_.stances[k].swing)) ++k;
    ASSERT_LT(k, gait_.stances.size());
    EXPECT_LT((gait_.stances[k].feet[0] - plan_.steps[i].left).norm(), 1e-12);
    EXPECT_LT((gait_.stances[k].feet[1] - plan_.steps[i].right).norm(), 1e-12);
    ++k;
  }
}

TEST_F(GaitFromPlan, OneFootMovesAndHindFeetReuseFrontFootholds) {
  ASSERT_TRUE(gait_.is_success()) << gait_.message;
  EXPECT_FALSE(gait_.stances[0].swing.has_value());
  for (std::size_t k = 1; k < gait_.stances.size(); ++k) {
    const Stance& s = gait_.stances[k];
    ASSERT_TRUE(s.swing.has_value());
    int moved = 0;
    for (int l = 0; l < kNumLegs; ++l) {
      if ((s.feet[l] - gait_.stances[k - 1].feet[l]).norm() > 1e-12) {
        ++moved;
        EXPECT_EQ(l, legIndex(*s.swing));
      }
    }
    EXPECT_EQ(moved, 1) << "stance " << k;
    if (!isFrontLeg(*s.swing)) {
      const int front = isLeftLeg(*s.swing) ? 0 : 1;
      bool found = false;
      for (std::size_t j = 0; j < k; ++j) {
        found |= (gait_.stances[j].feet[front] - s.feet[legIndex(*s.swing)]).norm() < 1e-12;
      }
      EXPECT_TRUE(found) << "stance " << k << ": hind foothold is not an earlier front foothold";
    }
  }
}

TEST_F(GaitFromPlan, StancesAreIkFeasibleAndStaticallyStable) {
  ASSERT_TRUE(gait_.is_success()) << gait_.message;
  const Model& m = spotModel();
  Data d(m);
  auto checkConfig = [&](const std::array<Eigen::Vector3d, 4>& feet, const BodyPose& body,
                         const Vector12d& q) {
    forwardKinematics(m, d, body.transform(), q);
    for (int l = 0; l < 4; ++l) {
      EXPECT_LT((d.foot_position[l] - footTargetFromContact(m, feet[l])).norm(), 1e-9);
    }
    EXPECT_TRUE(((q - m.q_lower).array() >= 0).all() && ((m.q_upper - q).array() >= 0).all());
    return centerOfMass(m, d);
  };
  for (std::size_t k = 0; k < gait_.stances.size(); ++k) {
    const Stance& s = gait_.stances[k];
    const Eigen::Vector3d com = checkConfig(s.feet, s.body, s.q);
    EXPECT_LT((com - s.com).norm(), 1e-12);
    EXPECT_TRUE(insideConvexHull(com.head<2>(), s.feet)) << "stance " << k;
    if (k == 0) continue;
    ASSERT_TRUE(s.support.has_value());
    const SupportPhase& sp = *s.support;
    std::array<Eigen::Vector2d, 3> tri;
    int n = 0;
    for (Leg leg : kAllLegs) {
      if (leg != *s.swing) tri[n++] = s.feet[legIndex(leg)].head<2>();
    }
    const Eigen::Vector3d c0 = checkConfig(gait_.stances[k - 1].feet, sp.body, sp.q_liftoff);
    const Eigen::Vector3d c1 = checkConfig(s.feet, sp.body, sp.q_touchdown);
    // CoM at least com_margin (0.02 m) inside the three stance feet's triangle, 1e-9 round-off.
    EXPECT_GE(triangleMargin(c0.head<2>(), tri[0], tri[1], tri[2]), 0.02 - 1e-9) << "stance " << k;
    EXPECT_GE(triangleMargin(c1.head<2>(), tri[0], tri[1], tri[2]), 0.02 - 1e-9) << "stance " << k;
  }
}

TEST(Gait, UnreachableStepIsReported) {
  const Terrain t = loadTerrain(kData + "/terrain.json");
  const GaitResult g = buildGait(spotModel(), loadPlan(kData + "/plan_unreachable.json", &t), t);
  EXPECT_FALSE(g.is_success());
  EXPECT_EQ(g.failed_plan_step, 2);
  ASSERT_TRUE(g.failed_leg.has_value());
  EXPECT_EQ(*g.failed_leg, Leg::kFrontLeft);
  EXPECT_TRUE(std::regex_search(g.message, std::regex("front_left.*out of reach"))) << g.message;
}

TEST(Gait, MalformedPlanAndTerrain) {
  auto expectError = [](auto fn, const std::string& pattern) {
    try {
      fn();
      ADD_FAILURE() << "expected InputError matching " << pattern;
    } catch (const InputError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
    }
  };
  expectError([] { (void)loadPlan(kData + "/plan_malformed.json"); },
              "steps\\[0\\]\\.left: expected \\[x, y\\]");
  expectError([] { (void)parsePlan("{\"status\": \"optimal\", \"steps\": [}"); }, "invalid JSON");
  expectError([] { (void)parsePlan("{\"status\": \"infeasible\", \"steps\": []}"); },
              "plan.status");
  expectError([] { (void)parsePlan("{\"status\": \"optimal\"}"); }, "missing field \"steps\"");
  expectError([] {
    (void)parsePlan(R"({"status": "optimal", "steps": [{"left": [0, 0.2], "right": [0, -0.2]},
                       {"left": [0.1, 0.2], "right": [0.1, -0.2], "moved": "left"}]})");
  }, "both front feet move");
  expectError([] { (void)parseTerrain(R"({"stones": [{"name": "a", "polygon": [[0, 0]]}]})"); },
              "at least 3 vertices");
  expectError([] { (void)loadPlan("/nonexistent/plan.json"); }, "cannot open plan");
}

TEST(Gait, CliExitCodes) {
  const std::string exe = SPOT_GAIT_EXE;
  const std::string out = ::testing::TempDir() + "/spot_gait_test.json";
  auto run = [&](const std::string& plan) {
    const std::string cmd = exe + " --plan " + kData + "/" + plan + " --terrain " + kData +
                            "/terrain.json --out " + out + " > /dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  EXPECT_EQ(run("plan.json"), 0);
  EXPECT_EQ(run("plan_unreachable.json"), 3);
  EXPECT_EQ(run("plan_malformed.json"), 2);
}

}  // namespace
}  // namespace spot_kinematics

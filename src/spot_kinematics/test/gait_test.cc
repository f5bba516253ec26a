#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <cstdlib>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "spot_kinematics/body_pose.h"
#include "spot_kinematics/data.h"
#include "spot_kinematics/gait.h"
#include "spot_kinematics/kinematics.h"
#include "gait_checks.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

using test::SpotModel;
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
  const BodyPose b = BodyPoseFromFootholds(f);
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
    terrain_ = LoadTerrain(kData + "/terrain.json");
    plan_ = LoadPlan(kData + "/plan.json", &terrain_);
    gait_ = BuildGait(SpotModel(), plan_, terrain_);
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
    while (k < gait_.stances.size() && !IsFrontLeg(*gait_.stances[k].swing)) ++k;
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
        EXPECT_EQ(l, LegIndex(*s.swing));
      }
    }
    EXPECT_EQ(moved, 1) << "stance " << k;
    if (!IsFrontLeg(*s.swing)) {
      const int front = IsLeftLeg(*s.swing) ? 0 : 1;
      bool found = false;
      for (std::size_t j = 0; j < k; ++j) {
        found |= (gait_.stances[j].feet[front] - s.feet[LegIndex(*s.swing)]).norm() < 1e-12;
      }
      EXPECT_TRUE(found) << "stance " << k << ": hind foothold is not an earlier front foothold";
    }
  }
}

TEST_F(GaitFromPlan, StancesAreIkFeasibleAndStaticallyStable) {
  ASSERT_TRUE(gait_.is_success()) << gait_.message;
  const Model& m = SpotModel();
  Data d(m);
  auto check_config = [&](const std::array<Eigen::Vector3d, 4>& feet, const BodyPose& body,
                         const Vector12d& q) {
    ForwardKinematics(m, d, body.transform(), q);
    for (int l = 0; l < 4; ++l) {
      EXPECT_LT((d.foot_position[l] - FootTargetFromContact(m, feet[l])).norm(), 1e-9);
    }
    EXPECT_TRUE(((q - m.q_lower).array() >= 0).all() && ((m.q_upper - q).array() >= 0).all());
    return CenterOfMass(m, d);
  };
  for (std::size_t k = 0; k < gait_.stances.size(); ++k) {
    const Stance& s = gait_.stances[k];
    const Eigen::Vector3d com = check_config(s.feet, s.body, s.q);
    EXPECT_LT((com - s.com).norm(), 1e-12);
    EXPECT_TRUE(InsideConvexHull(com.head<2>(), s.feet)) << "stance " << k;
    if (k == 0) continue;
    ASSERT_TRUE(s.support.has_value());
    const SupportPhase& sp = *s.support;
    std::array<Eigen::Vector2d, 3> tri;
    int n = 0;
    for (Leg leg : kAllLegs) {
      if (leg != *s.swing) tri[n++] = s.feet[LegIndex(leg)].head<2>();
    }
    const Eigen::Vector3d c0 = check_config(gait_.stances[k - 1].feet, sp.body, sp.q_liftoff);
    const Eigen::Vector3d c1 = check_config(s.feet, sp.body, sp.q_touchdown);
    // CoM at least com_margin (0.02 m) inside the three stance feet's triangle, 1e-9 round-off.
    EXPECT_GE(TriangleMargin(c0.head<2>(), tri[0], tri[1], tri[2]), 0.02 - 1e-9) << "stance " << k;
    EXPECT_GE(TriangleMargin(c1.head<2>(), tri[0], tri[1], tri[2]), 0.02 - 1e-9) << "stance " << k;
  }
}

TEST_F(GaitFromPlan, PassesEveryGaitCheck) {
  EXPECT_TRUE(test::ValidGait(SpotModel(), plan_, terrain_, gait_));
}

// Plans written by footstep_plan (test/data, regenerate with the commands in README.md).
struct PlannerCase {
  const char* terrain;
  const char* plan;
};

void PrintTo(const PlannerCase& c, std::ostream* os) { *os << c.terrain << " + " << c.plan; }

class GaitFromPlanner : public ::testing::TestWithParam<PlannerCase> {};

TEST_P(GaitFromPlanner, BuildsAValidGait) {
  const Terrain t = LoadTerrain(kData + "/" + GetParam().terrain);
  const PairPlan p = LoadPlan(kData + "/" + GetParam().plan, &t);
  const GaitResult g = BuildGait(SpotModel(), p, t);
  ASSERT_TRUE(g.is_success()) << g.message;
  EXPECT_TRUE(test::ValidGait(SpotModel(), p, t, g));
  // The hind feet keep up: at most a third of the front steps go without a hind step.
  EXPECT_LE(3 * g.hind_steps_skipped, static_cast<int>(p.steps.size()) - 1);
}

INSTANTIATE_TEST_SUITE_P(
    Planner, GaitFromPlanner,
    ::testing::Values(
        // The pipeline's options (README.md): --step 0.4 --sprawl-x 0.3 --sprawl-y 0.4
        // --lr-margin 0.3 --heading +x, on the built-in default terrain and a jittered grid.
        PlannerCase{"default_terrain.json", "default_plan_recommended.json"},
        PlannerCase{"grid_terrain.json", "grid_plan_recommended.json"},
        // The issue's second reproduction (planner defaults + --lr-margin 0.2 --heading +x): it
        // used to fail at plan step 5 with "front_right: target out of reach".
        PlannerCase{"default_terrain.json", "default_plan_lr_margin_0.2.json"}),
    [](const ::testing::TestParamInfo<PlannerCase>& param_info) {
      std::string name = param_info.param.plan;
      name = name.substr(0, name.find(".json"));
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

// The issue's first reproduction: the planner's defaults allow the front feet to meet and cross
// (no left-right margin), which no crawl can walk; the gait reports it instead of building one.
TEST(Gait, PlannerDefaultsWithoutLrMarginAreReported) {
  const Terrain t = LoadTerrain(kData + "/default_terrain.json");
  const GaitResult g =
      BuildGait(SpotModel(), LoadPlan(kData + "/default_plan_planner_defaults.json", &t), t);
  ASSERT_FALSE(g.is_success());
  EXPECT_EQ(g.failed_plan_step, 2);
  EXPECT_TRUE(std::regex_search(g.message, std::regex("front_left and front_right footholds closer than")))
      << g.message;
  EXPECT_FALSE(g.stances.empty());  // the partial gait up to the failure
}

/// The smallest CoM margin of a gait's support phases, recomputed here (FK of the support
/// pose with the lift-off and touch-down configurations, the triangle of the three stance feet).
double MinSupportComMargin(const GaitResult& g) {
  const Model& m = SpotModel();
  Data d(m);
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < g.stances.size(); ++k) {
    const Stance& s = g.stances[k];
    std::array<Eigen::Vector2d, 3> tri;
    int n = 0;
    for (Leg leg : kAllLegs) {
      if (leg != *s.swing) tri[n++] = s.feet[LegIndex(leg)].head<2>();
    }
    for (const Vector12d& q : {s.support->q_liftoff, s.support->q_touchdown}) {
      const Eigen::Vector3d c = CenterOfMass(m, d, s.support->body.transform(), q);
      least = std::min(least, TriangleMargin(c.head<2>(), tri[0], tri[1], tri[2]));
    }
  }
  return least;
}

// GaitOptions::preferred_com_margins: on the default terrain's recommended plan the gait with
// com_margin 0.04 swings with the CoM 4.1 cm inside a support triangle; preferring 0.07 builds
// another gait (other hind choices) whose every swing keeps the CoM >= 7 cm inside.
TEST(Gait, PreferredComMarginBuildsTheGaitWithTheLargerMargin) {
  const Terrain t = LoadTerrain(kData + "/default_terrain.json");
  const PairPlan p = LoadPlan(kData + "/default_plan_recommended.json", &t);
  GaitOptions plain;
  plain.com_margin = 0.04;
  const GaitResult g0 = BuildGait(SpotModel(), p, t, plain);
  ASSERT_TRUE(g0.is_success()) << g0.message;
  EXPECT_EQ(g0.com_margin, 0.04);
  EXPECT_LT(MinSupportComMargin(g0), 0.07);
  GaitOptions preferred = plain;
  preferred.preferred_com_margins = {0.07, 0.055};
  const GaitResult g = BuildGait(SpotModel(), p, t, preferred);
  ASSERT_TRUE(g.is_success()) << g.message;
  EXPECT_EQ(g.com_margin, 0.07);
  EXPECT_GE(MinSupportComMargin(g), 0.07 - 1e-9);
  GaitOptions check = preferred;
  check.com_margin = 0.07;
  EXPECT_TRUE(test::ValidGait(SpotModel(), p, t, g, check));
}

// A preferred margin no gait of the plan can hold is skipped: the gait is the plain one.
TEST(Gait, PreferredComMarginFallsBackToComMargin) {
  const Terrain t = LoadTerrain(kData + "/default_terrain.json");
  const PairPlan p = LoadPlan(kData + "/default_plan_lr_margin_0.2.json", &t);
  GaitOptions plain;
  plain.com_margin = 0.04;
  const GaitResult g0 = BuildGait(SpotModel(), p, t, plain);
  ASSERT_TRUE(g0.is_success()) << g0.message;
  GaitOptions preferred = plain;
  preferred.preferred_com_margins = {0.3, 0.02};  // 0.3: no triangle holds it; 0.02 < com_margin: skipped
  const GaitResult g = BuildGait(SpotModel(), p, t, preferred);
  ASSERT_TRUE(g.is_success()) << g.message;
  EXPECT_EQ(g.com_margin, 0.04);
  ASSERT_EQ(g.stances.size(), g0.stances.size());
  for (std::size_t k = 0; k < g.stances.size(); ++k) {
    for (int l = 0; l < kNumLegs; ++l) EXPECT_EQ(g.stances[k].feet[l], g0.stances[k].feet[l]) << k;
  }
  EXPECT_GE(MinSupportComMargin(g), 0.04 - 1e-9);
}

// The checker itself: each corruption of a valid gait must be caught.
TEST(GaitChecks, DetectCorruptedGaits) {
  const Terrain t = LoadTerrain(kData + "/default_terrain.json");
  const PairPlan p = LoadPlan(kData + "/default_plan_recommended.json", &t);
  const GaitResult good = BuildGait(SpotModel(), p, t);
  ASSERT_TRUE(test::ValidGait(SpotModel(), p, t, good));
  std::size_t hind = 0, front = 0;
  for (std::size_t k = 1; k < good.stances.size(); ++k) {
    if (!IsFrontLeg(*good.stances[k].swing) && hind == 0) hind = k;
    if (IsFrontLeg(*good.stances[k].swing) && front == 0) front = k;
  }
  ASSERT_GT(hind, 0u);
  ASSERT_GT(front, 0u);
  auto expect_caught = [&](const char* what, auto corrupt) {
    GaitResult g = good;
    corrupt(g);
    EXPECT_FALSE(test::ValidGait(SpotModel(), p, t, g)) << what;
  };
  expect_caught("hind foot off the front footholds", [&](GaitResult& g) {
    const int l = LegIndex(*g.stances[hind].swing);
    for (std::size_t k = hind; k < g.stances.size() && g.stances[k].feet[l] == good.stances[hind].feet[l]; ++k) {
      g.stances[k].feet[l].x() += 0.05;
    }
  });
  expect_caught("two feet move", [&](GaitResult& g) { g.stances[front].feet[2].x() += 0.01; });
  expect_caught("wrong joint angle", [&](GaitResult& g) { g.stances[front].q(4) += 0.01; });
  expect_caught("support pose off", [&](GaitResult& g) { g.stances[front].support->body.xyz.x() += 0.3; });
  expect_caught("CoM margin", [&](GaitResult& g) {
    // Keep the IK consistent at a shifted support pose so only the CoM condition can fail.
    SupportPhase& sp = *g.stances[front].support;
    sp.body.xyz.head<2>() = good.stances[front - 1].body.xyz.head<2>();
    std::array<Eigen::Vector3d, 4> t0, t1;
    for (int l = 0; l < 4; ++l) {
      t0[l] = FootTargetFromContact(SpotModel(), good.stances[front - 1].feet[l]);
      t1[l] = FootTargetFromContact(SpotModel(), good.stances[front].feet[l]);
    }
    const IkResult a = InverseKinematics(SpotModel(), sp.body.transform(), t0);
    const IkResult b = InverseKinematics(SpotModel(), sp.body.transform(), t1);
    ASSERT_TRUE(a.is_success() && b.is_success());
    sp.q_liftoff = a.q;
    sp.q_touchdown = b.q;
  });
  expect_caught("a plan step missing", [&](GaitResult& g) { g.stances.resize(front); });
  expect_caught("body not the paper's", [&](GaitResult& g) {
    for (Stance& s : g.stances) {
      if (!s.body_adjusted) {
        s.body.yaw += 1e-6;
        break;
      }
    }
  });
  expect_caught("failed status", [&](GaitResult& g) { g.status = GaitStatus::kUnreachable; });
  expect_caught("stance turned beyond max_yaw_change", [&](GaitResult& g) {
    g.stances[front].body.yaw += 0.25;
    g.stances[front].body_adjusted = true;
  });
}

// Max |wrapped yaw difference| over consecutive stances (and stance -> support -> stance).
double MaxYawChange(const GaitResult& g) {
  auto turn = [](double a, double b) { return std::abs(std::remainder(b - a, 2.0 * 3.14159265358979323846)); };
  double worst = 0.0;
  for (std::size_t k = 1; k < g.stances.size(); ++k) {
    const Stance& p = g.stances[k - 1];
    const Stance& s = g.stances[k];
    worst = std::max(worst, turn(p.body.yaw, s.body.yaw));
    if (s.support) {
      worst = std::max({worst, turn(p.body.yaw, s.support->body.yaw),
                        turn(s.support->body.yaw, s.body.yaw)});
    }
  }
  return worst;
}

// spot_wbc bounds the body orientation within 0.1 rad of the mid-yaw of consecutive stances, end
// states included: consecutive stances may differ by at most 0.2 rad. On this 2 x 4 grid
// (terrain_gen --rows 2 --cols 4 --stone-size 0.3 --gap 0.06 --seed 1; footstep_plan --sprawl-x
// 0.3 --sprawl-y 0.4 --lr-margin 0.3 --heading +x) the unlimited support-pose search turned the
// body by 0.295 rad between stances; every consecutive pair now stays within max_yaw_change.
TEST(Gait, ConsecutiveBodyYawsStayWithinMaxYawChange) {
  EXPECT_DOUBLE_EQ(GaitOptions{}.max_yaw_change, 0.18);
  EXPECT_LT(GaitOptions{}.max_yaw_change, 2 * 0.1);  // below spot_wbc's 2 x orientation_bound
  for (const auto& [terrain, plan] :
       {std::pair{"grid_2x4_terrain.json", "grid_2x4_plan_recommended.json"},
        std::pair{"grid_terrain.json", "grid_plan_recommended.json"},
        std::pair{"default_terrain.json", "default_plan_recommended.json"}}) {
    const Terrain t = LoadTerrain(kData + "/" + terrain);
    const PairPlan p = LoadPlan(kData + "/" + plan, &t);
    const GaitResult g = BuildGait(SpotModel(), p, t);
    ASSERT_TRUE(g.is_success()) << plan << ": " << g.message;
    EXPECT_TRUE(test::ValidGait(SpotModel(), p, t, g)) << plan;
    EXPECT_LE(MaxYawChange(g), GaitOptions{}.max_yaw_change + 1e-9) << plan;
  }
  // A tighter limit is honoured too (or the gait says it cannot be built).
  const Terrain t = LoadTerrain(kData + "/grid_2x4_terrain.json");
  const PairPlan p = LoadPlan(kData + "/grid_2x4_plan_recommended.json", &t);
  GaitOptions tight;
  tight.max_yaw_change = 0.12;
  const GaitResult g = BuildGait(SpotModel(), p, t, tight);
  if (g.is_success()) {
    EXPECT_TRUE(test::ValidGait(SpotModel(), p, t, g, tight));
    EXPECT_LE(MaxYawChange(g), 0.12 + 1e-9);
  } else {
    EXPECT_FALSE(g.message.empty());
  }
}

TEST(Gait, UnreachableStepIsReported) {
  const Terrain t = LoadTerrain(kData + "/terrain.json");
  const GaitResult g = BuildGait(SpotModel(), LoadPlan(kData + "/plan_unreachable.json", &t), t);
  EXPECT_FALSE(g.is_success());
  EXPECT_EQ(g.failed_plan_step, 2);
  ASSERT_TRUE(g.failed_leg.has_value());
  EXPECT_EQ(*g.failed_leg, Leg::kFrontLeft);
  EXPECT_TRUE(std::regex_search(g.message, std::regex("front_left.*out of reach"))) << g.message;
  EXPECT_GE(g.stances.size(), 2u);  // the partial gait: the start and the first step at least
  const std::string json = GaitToJson(SpotModel(), g);
  EXPECT_NE(json.find("\"error\""), std::string::npos);
  EXPECT_NE(json.find("\"unreachable\""), std::string::npos);
}

TEST(Gait, SvgShowsEveryStance) {
  const Terrain t = LoadTerrain(kData + "/default_terrain.json");
  const PairPlan p = LoadPlan(kData + "/default_plan_recommended.json", &t);
  const GaitResult g = BuildGait(SpotModel(), p, t);
  ASSERT_TRUE(g.is_success()) << g.message;
  const std::string svg = GaitToSvg(SpotModel(), g, t);
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (auto pos = svg.find(what); pos != std::string::npos; pos = svg.find(what, pos + 1)) ++n;
    return n;
  };
  EXPECT_EQ(svg.rfind("<svg xmlns", 0), 0u);
  EXPECT_EQ(count("<svg"), g.stances.size() + 2);  // document + overview + one per stance
  EXPECT_EQ(count("<svg"), count("</svg>"));
  EXPECT_EQ(count("fill=\"#fff2a8\""), g.stances.size() - 1);  // a support triangle per swing
  // Every stance is labelled with its index and swing foot.
  const std::regex label(">[0-9]+: (front|rear)_(left|right)");
  EXPECT_EQ(static_cast<std::size_t>(std::distance(
                std::sregex_iterator(svg.begin(), svg.end(), label), std::sregex_iterator())),
            g.stances.size() - 1);
  // A failed gait still draws, with the reason in the title (escaped: "<" and ">").
  const Terrain t0 = LoadTerrain(kData + "/terrain.json");
  const GaitResult bad =
      BuildGait(SpotModel(), LoadPlan(kData + "/plan_unreachable.json", &t0), t0);
  const std::string bad_svg = GaitToSvg(SpotModel(), bad, t0);
  EXPECT_NE(bad_svg.find("FAILED: plan step 2"), std::string::npos);
}

TEST(Gait, MalformedPlanAndTerrain) {
  auto expect_error = [](auto fn, const std::string& pattern) {
    try {
      fn();
      ADD_FAILURE() << "expected InputError matching " << pattern;
    } catch (const InputError& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern))) << e.what();
    }
  };
  expect_error([] { (void)LoadPlan(kData + "/plan_malformed.json"); },
              "steps\\[0\\]\\.left: expected \\[x, y\\]");
  expect_error([] { (void)ParsePlan("{\"status\": \"optimal\", \"steps\": [}"); }, "invalid JSON");
  expect_error([] { (void)ParsePlan("{\"status\": \"infeasible\", \"steps\": []}"); },
              "plan.status");
  expect_error([] { (void)ParsePlan("{\"status\": \"optimal\"}"); }, "missing field \"steps\"");
  expect_error([] {
    (void)ParsePlan(R"({"status": "optimal", "steps": [{"left": [0, 0.2], "right": [0, -0.2]},
                       {"left": [0.1, 0.2], "right": [0.1, -0.2], "moved": "left"}]})");
  }, "both front feet move");
  // terrain_io's reader: the JSON path and the problem.
  expect_error([] { (void)ParseTerrain(R"({"stones": [{"name": "a", "polygon": [[0, 0]]}]})"); },
              "/stones/0/polygon: .*at least 3");
  expect_error([] { (void)LoadPlan("/nonexistent/plan.json"); }, "cannot open plan");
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
  std::remove(out.c_str());
  EXPECT_EQ(run("plan.json"), 0);
  EXPECT_TRUE(std::ifstream(out).good());
  std::remove(out.c_str());
  EXPECT_EQ(run("plan_unreachable.json"), 3);
  EXPECT_FALSE(std::ifstream(out).good()) << "exit 3 writes nothing";
  EXPECT_EQ(run("plan_malformed.json"), 2);
  EXPECT_FALSE(std::ifstream(out).good());
  // --svg is written with the gait; on exit 3 neither is.
  const std::string svg = ::testing::TempDir() + "/spot_gait_test.svg";
  for (const char* plan : {"plan.json", "plan_unreachable.json"}) {
    std::remove(svg.c_str());
    const std::string cmd = exe + " --plan " + kData + "/" + plan + " --terrain " + kData +
                            "/terrain.json --out " + out + " --svg " + svg + " > /dev/null 2>&1";
    (void)std::system(cmd.c_str());
    std::ifstream in(svg);
    std::string first;
    std::getline(in, first);
    if (std::string(plan) == "plan.json") {
      EXPECT_EQ(first.rfind("<svg", 0), 0u) << plan;
    } else {
      EXPECT_FALSE(in.good()) << plan;
    }
  }
}

}  // namespace
}  // namespace spot_kinematics

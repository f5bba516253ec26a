// The one gait reader (ParseGait / LoadGait) and the gait-on-terrain check: a gait written by
// GaitToJson reads back exactly; every malformed field is an InputError naming the source and
// the JSON path; a gait off its terrain is refused naming the stance and the foot.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "spot_kinematics/gait.h"
#include "spot_kinematics/straight_plan.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

using test::SpotModel;

Terrain FlatGround(double x0 = -1.5, double x1 = 3.0) {
  Terrain t;
  t.stones.push_back({"ground", {{x0, -1.0}, {x1, -1.0}, {x1, 1.0}, {x0, 1.0}}, 0.0});
  return t;
}

GaitResult StraightGait(int n) {
  return BuildGait(SpotModel(), StraightPairPlan(n, 0.15), FlatGround());
}

TEST(GaitFile, RoundTripsGaitToJson) {
  const GaitResult g = StraightGait(2);
  ASSERT_TRUE(g.is_success()) << g.message;
  const std::vector<Stance> st = ParseGait(GaitToJson(SpotModel(), g), &SpotModel());
  ASSERT_EQ(st.size(), g.stances.size());
  for (std::size_t k = 0; k < st.size(); ++k) {
    const Stance& a = st[k];
    const Stance& b = g.stances[k];
    // GaitToJson writes 17 significant digits (nlohmann::json): the round trip is exact to 1e-12.
    EXPECT_LT((a.q - b.q).norm(), 1e-12);
    EXPECT_LT((a.body.xyz - b.body.xyz).norm(), 1e-12);
    EXPECT_NEAR(a.body.yaw, b.body.yaw, 1e-12);
    EXPECT_LT((a.com - b.com).norm(), 1e-12);
    EXPECT_EQ(a.body_adjusted, b.body_adjusted);
    EXPECT_EQ(a.swing, b.swing);
    for (int l = 0; l < kNumLegs; ++l) EXPECT_LT((a.feet[l] - b.feet[l]).norm(), 1e-12);
    ASSERT_EQ(a.support.has_value(), b.support.has_value());
    if (a.support) {
      EXPECT_LT((a.support->q_liftoff - b.support->q_liftoff).norm(), 1e-12);
      EXPECT_LT((a.support->q_touchdown - b.support->q_touchdown).norm(), 1e-12);
      EXPECT_LT((a.support->body.xyz - b.support->body.xyz).norm(), 1e-12);
      EXPECT_LT((a.support->com_liftoff - b.support->com_liftoff).norm(), 1e-12);
      EXPECT_NEAR(a.support->margin, b.support->margin, 1e-12);
      EXPECT_NEAR(a.support->leg_margin, b.support->leg_margin, 1e-12);
    }
  }
}

TEST(GaitFile, RejectsMalformedInputNamingSourceAndField) {
  const GaitResult g = StraightGait(2);
  ASSERT_TRUE(g.is_success()) << g.message;
  const nlohmann::json j = nlohmann::json::parse(GaitToJson(SpotModel(), g));
  ASSERT_GE(j["stances"].size(), 3u);
  auto expect_error = [&](const nlohmann::json& bad, const std::string& needle) {
    try {
      (void)ParseGait(bad.dump(), &SpotModel(), "g.json");
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("g.json: ", 0), 0u) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << "expected '" << needle << "' in: " << what;
    }
  };
  EXPECT_THROW((void)ParseGait("{", &SpotModel()), InputError);
  EXPECT_THROW((void)ParseGait("[]", &SpotModel()), InputError);
  auto bad = j;
  bad["stances"][1]["q"].erase(0);
  expect_error(bad, "/stances/1/q: expected an array of 12 numbers");
  bad = j;
  bad["status"] = "unreachable";
  expect_error(bad, "/status");
  bad = j;
  bad["joint_names"][0] = "x";
  expect_error(bad, "/joint_names/0");
  bad = j;
  bad["stances"][1]["support"] = nullptr;
  expect_error(bad, "/stances/1/support: a stance after the first needs its support phase");
  bad = j;
  bad["stances"][0]["feet"]["rear_left"] = {1, "a", 2};
  expect_error(bad, "/stances/0/feet/rear_left/1: expected a number");
  bad = j;
  bad["stances"][2]["body"]["xyz"][2] = 1e300;
  expect_error(bad, "/stances/2/body/xyz/2: magnitude above 10^6");
  bad = j;
  bad["stances"] = nlohmann::json::array();
  expect_error(bad, "/stances: expected a non-empty array");
  bad = j;
  bad["stances"][0]["swing"] = "front_left";
  expect_error(bad, "/stances/0/swing: the first stance has no swing leg");
  bad = j;
  bad["stances"][1]["swing"] = nullptr;
  expect_error(bad, "/stances/1/swing: a stance after the first needs its swing leg");
  bad = j;
  bad["stances"][1]["swing"] = "middle_left";
  expect_error(bad, "/stances/1/swing: unknown leg");
  // A stance that moves a foot other than its swing foot.
  bad = j;
  const std::string swing = bad["stances"][1]["swing"];
  const std::string other = swing == "rear_right" ? "rear_left" : "rear_right";
  bad["stances"][1]["feet"][other][0] = bad["stances"][1]["feet"][other][0].get<double>() + 0.01;
  expect_error(bad, "/stances/1/feet/" + other + ": moved, but this stance's swing leg is " + swing);
  // Without a model the joint names are not checked; everything else is.
  bad = j;
  bad["joint_names"][0] = "x";
  EXPECT_NO_THROW((void)ParseGait(bad.dump()));
}

TEST(GaitFile, LoadNamesTheFile) {
  try {
    (void)LoadGait("/nonexistent/gait.json");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/gait.json"), std::string::npos) << e.what();
  }
}

TEST(GaitFile, GaitOnTerrain) {
  const GaitResult g = StraightGait(2);
  ASSERT_TRUE(g.is_success()) << g.message;
  EXPECT_NO_THROW(CheckGaitOnTerrain(g.stances, FlatGround()));
  // Ground that ends before the walk does: some foot is off every stone.
  try {
    CheckGaitOnTerrain(g.stances, FlatGround(-1.5, 0.2), "g.json", "t.json");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("g.json: /stances/"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is on no stone of t.json"), std::string::npos) << e.what();
  }
  // Ground 5 cm above the feet: on the stone in x-y, not at its height.
  Terrain raised = FlatGround();
  raised.stones[0].z = 0.05;
  try {
    CheckGaitOnTerrain(g.stances, raised, "g.json", "t.json");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/stances/0/feet/front_left"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not at the height of stone 'ground'"), std::string::npos)
        << e.what();
  }
  // Within the tolerances: a foot 4 mm beyond the edge, 1.5 cm above the stone.
  std::vector<Stance> nudged = g.stances;
  Terrain edge = FlatGround();
  const double x_max = [&] {
    double m = -1e9;
    for (const Stance& s : nudged) for (const auto& f : s.feet) m = std::max(m, f.x());
    return m;
  }();
  edge.stones[0].polygon = {{-1.5, -1.0}, {x_max - 0.004, -1.0}, {x_max - 0.004, 1.0}, {-1.5, 1.0}};
  edge.stones[0].z = 0.015;
  EXPECT_NO_THROW(CheckGaitOnTerrain(nudged, edge));
}

}  // namespace
}  // namespace spot_kinematics

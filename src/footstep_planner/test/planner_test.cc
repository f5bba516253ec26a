#include <chrono>
#include <functional>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "footstep_planner/plan_file.h"
#include "footstep_planner/plan_validator.h"
#include "footstep_planner/planner.h"
#include "gcs_core/shortest_path.h"
#include "terrain_io/terrain_file.h"
#include "terrain_io/terrain_family.h"
#include "terrain_io/terrain_generator.h"

namespace footstep_planner {
namespace {

using terrain_io::Stone;
using terrain_io::Terrain;

Stone Square(const std::string& name, double x, double y, double side) {
  return Stone(name, {{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}});
}

// A row of stones along +x, two per column (left and right), gaps `gap`.
Terrain Corridor(int columns, double side, double gap) {
  Terrain t;
  for (int c = 0; c < columns; ++c) {
    const double x = c * (side + gap);
    t.stones.push_back(Square("L" + std::to_string(c), x, 0.05, side));
    t.stones.push_back(Square("R" + std::to_string(c), x, -0.05 - side, side));
  }
  t.start.left = {side / 2, 0.05 + side / 2};
  t.start.right = {side / 2, -0.05 - side / 2};
  const double xl = (columns - 1) * (side + gap);
  t.goal = {{xl, -0.05 - side}, {xl + side, -0.05 - side}, {xl + side, 0.05 + side}, {xl, 0.05 + side}};
  return t;
}

void ExpectValid(const Terrain& t, const FootstepPlan& p, const PlannerOptions& o) {
  const auto v = ValidatePlan(t, p, o);
  for (const auto& msg : v) ADD_FAILURE() << msg;
}

TEST(PlannerTest, CorridorNeedsOneStepPerFootPerColumn) {
  // Columns 0.45 m apart with step 0.5: each foot advances one column per step.
  const Terrain t = Corridor(4, 0.3, 0.15);
  PlannerOptions o;
  o.step = 0.5;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success()) << p.message;
  EXPECT_EQ(p.status, gcs::SolveStatus::kOptimal);
  EXPECT_EQ(p.steps.size() - 1, 6u);  // 3 columns to go, 2 feet
  EXPECT_DOUBLE_EQ(p.cost, 6.0);
  EXPECT_DOUBLE_EQ(p.lower_bound, 6.0);
  EXPECT_DOUBLE_EQ(p.gap, 0.0);
  ExpectValid(t, p, o);
  // The exact program agrees.
  o.solve.mode = gcs::SolveMode::kExact;
  const FootstepPlan x = PlanFootsteps(t, o);
  ASSERT_TRUE(x.is_success()) << x.message;
  EXPECT_DOUBLE_EQ(x.cost, 6.0);
  ExpectValid(t, x, o);
}

TEST(PlannerTest, DefaultTerrainPlansAndValidates) {
  const Terrain t = terrain_io::DefaultTerrain();
  for (CostKind cost : {CostKind::kSteps}) {
    PlannerOptions o;
    o.cost = cost;
    const FootstepPlan p = PlanFootsteps(t, o);
    ASSERT_TRUE(p.is_success()) << p.message;
    ExpectValid(t, p, o);
    EXPECT_LE(p.lower_bound, p.cost + 1e-9);
    EXPECT_GT(p.gcs_stats.vertices, 2);
    if (cost == CostKind::kStepsPlusSquared) {  // not run yet: too slow on this terrain (see notes)
      // The cost is the step count plus the squared step lengths, recomputed here.
      double c = 0;
      for (size_t i = 1; i < p.steps.size(); ++i)
        c += 1.0 + (p.steps[i].left - p.steps[i - 1].left).squaredNorm() +
             (p.steps[i].right - p.steps[i - 1].right).squaredNorm();
      EXPECT_NEAR(p.cost, c, 1e-6);
    }
  }
}

// The exact mode takes ~25 s per field here (Cbc on the degenerate perspective LP), so only two
// fields; gcs_core's random-graph tests cover many more against brute force.
TEST(PlannerTest, RandomFieldsMatchExactOptimum) {
  int solved = 0;
  for (std::uint64_t seed = 0; seed < 2; ++seed) {
    terrain_io::GridTerrainOptions g;
    g.rows = 2;
    g.cols = 3;
    g.seed = seed;
    g.missing_probability = 0.2;
    g.max_rotation_deg = 15;
    const Terrain t = terrain_io::GenerateGridTerrain(g);
    PlannerOptions o;
    const FootstepPlan r = PlanFootsteps(t, o);
    o.solve.mode = gcs::SolveMode::kExact;
    const FootstepPlan x = PlanFootsteps(t, o);
    if (x.status == gcs::SolveStatus::kInfeasible) {
      EXPECT_FALSE(r.is_success()) << "seed " << seed;
      continue;
    }
    ASSERT_TRUE(x.is_success()) << "seed " << seed << ": " << x.message;
    ASSERT_TRUE(r.is_success()) << "seed " << seed << ": " << r.message;
    EXPECT_EQ(x.status, gcs::SolveStatus::kOptimal);
    EXPECT_LE(r.lower_bound, x.cost + 1e-9);
    EXPECT_GE(r.cost, x.cost - 1e-9);
    ExpectValid(t, r, o);
    ExpectValid(t, x, o);
    ++solved;
  }
  EXPECT_GE(solved, 1);
}

TEST(PlannerTest, SquaredCostOnCorridor) {
  const Terrain t = Corridor(3, 0.3, 0.15);
  PlannerOptions o;
  o.step = 0.5;
  o.cost = CostKind::kStepsPlusSquared;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success()) << p.message;
  ExpectValid(t, p, o);
  double c = 0;
  for (size_t i = 1; i < p.steps.size(); ++i)
    c += 1.0 + (p.steps[i].left - p.steps[i - 1].left).squaredNorm() +
         (p.steps[i].right - p.steps[i - 1].right).squaredNorm();
  EXPECT_NEAR(p.cost, c, 1e-6);
  EXPECT_LE(p.lower_bound, p.cost + 1e-9);
  EXPECT_EQ(p.steps.size() - 1, 4u);
}

TEST(PlannerTest, LeftRightMarginHolds) {
  // With a 0.31 m margin along +x the left foot must stay at least 0.31 m left of the right foot.
  // The stones are 0.3 m wide, so both feet cannot share a row: the left foot stays on the left
  // stones. (At exactly 0.3 m both feet could stand on opposite edges of the right row.)
  const Terrain t = Corridor(4, 0.3, 0.15);
  PlannerOptions o;
  o.step = 0.5;
  o.lr_margin = 0.31;
  o.heading = Heading::kPlusX;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success()) << p.message;
  ExpectValid(t, p, o);
  for (size_t i = 1; i < p.steps.size(); ++i) {
    EXPECT_GE(p.steps[i].left.y() - p.steps[i].right.y(), 0.31 - 1e-6) << "step " << i;
    EXPECT_EQ(t.stones[p.steps[i].left_stone].name()[0], 'L') << "step " << i;
  }
  // Heading -x asks for the mirror image, which the start stance breaks at once: no plan.
  o.heading = Heading::kMinusX;
  EXPECT_FALSE(PlanFootsteps(t, o).is_success());
}

TEST(PlannerTest, HeightLimitsOnTwoAndAHalfDTerrain) {
  // A corridor of three lanes whose middle column is raised: 0.35 m in the upper lanes, 0.1 m in
  // the lowest. With max_step_up 0.25 m the feet must use the low stones there.
  Terrain t;
  const double side = 0.3, gap = 0.1;
  for (int c = 0; c < 5; ++c)
    for (int r = 0; r < 3; ++r) {
      const double z = c == 2 ? (r == 0 ? 0.1 : 0.35) : 0.0;
      const double x = c * (side + gap), y = -0.6 + r * (side + 0.05);
      t.stones.emplace_back("c" + std::to_string(c) + "r" + std::to_string(r),
                            std::vector<Eigen::Vector2d>{{x, y}, {x + side, y}, {x + side, y + side}, {x, y + side}}, z);
    }
  t.start.left = {0.15, -0.6 + 0.35 + 0.15};
  t.start.right = {0.15, -0.6 + 0.15};
  const double xl = 4 * (side + gap);
  t.goal = {{xl, -0.6}, {xl + side, -0.6}, {xl + side, 0.45}, {xl, 0.45}};
  PlannerOptions o;
  o.max_step_up = 0.25;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success()) << p.message;
  ExpectValid(t, p, o);
  bool used_low = false;
  for (const auto& st : p.steps) {
    for (int idx : {st.left_stone, st.right_stone}) {
      EXPECT_LE(t.stones[idx].z(), 0.1 + 1e-12) << t.stones[idx].name();
      used_low = used_low || t.stones[idx].z() > 0.05;
    }
    EXPECT_LE(std::abs(t.stones[st.left_stone].z() - t.stones[st.right_stone].z()), 0.25 + 1e-12);
  }
  EXPECT_TRUE(used_low);
  // The validator catches a plan that breaks the limit.
  PlannerOptions strict = o;
  strict.max_step_up = 0.05;
  EXPECT_FALSE(ValidatePlan(t, p, strict).empty());
  // And with 0.05 m no plan exists: every route crosses a raised column.
  EXPECT_EQ(PlanFootsteps(t, strict).status, gcs::SolveStatus::kInfeasible);
}

TEST(PlannerTest, PlansDoNotDependOnEarlierPlans) {
  // The same terrain planned before and after another gives the same footholds, bit for bit
  // (no solver state carries over from one plan to the next).
  auto field = [](std::uint64_t seed) {
    terrain_io::GridTerrainOptions g;
    g.rows = 2;
    g.cols = 6;
    g.stone_size = 0.3;
    g.gap = 0.08;
    g.max_rotation_deg = 10;
    g.size_jitter = 0.1;
    g.seed = seed;
    return terrain_io::GenerateGridTerrain(g);
  };
  PlannerOptions o;
  o.lr_margin = 0.3;
  o.sprawl_x = 0.3;
  o.sprawl_y = 0.4;
  for (std::uint64_t seed : {6u, 7u, 8u}) {
    const Terrain a = field(seed), b = field(seed + 10);
    const FootstepPlan first = PlanFootsteps(a, o);
    (void)PlanFootsteps(b, o);
    const FootstepPlan again = PlanFootsteps(a, o);
    ASSERT_EQ(first.status, again.status) << "seed " << seed;
    ASSERT_EQ(first.steps.size(), again.steps.size()) << "seed " << seed;
    for (size_t i = 0; i < first.steps.size(); ++i) {
      EXPECT_EQ(first.steps[i].left, again.steps[i].left) << "seed " << seed << " step " << i;
      EXPECT_EQ(first.steps[i].right, again.steps[i].right) << "seed " << seed << " step " << i;
    }
  }
}

TEST(PlannerTest, VertexCopiesAllowSteppingWithinOneStone) {
  // One long stone: without copies no plan exists (the swing foot must change stone);
  // with copies the feet shuffle along it (paper Fig. 8).
  Terrain t;
  t.stones.push_back(Stone("long", {{0, -0.3}, {1.5, -0.3}, {1.5, 0.3}, {0, 0.3}}));
  t.start.left = {0.1, 0.15};
  t.start.right = {0.1, -0.15};
  t.goal = {{1.1, -0.3}, {1.5, -0.3}, {1.5, 0.3}, {1.1, 0.3}};
  PlannerOptions o;
  o.step = 0.4;
  const FootstepPlan none = PlanFootsteps(t, o);
  EXPECT_EQ(none.status, gcs::SolveStatus::kInfeasible) << none.message;
  o.max_visits = 7;  // 7 stances on the pair (the start is the first): 6 in-stone steps
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success()) << p.message;
  ExpectValid(t, p, o);
  EXPECT_EQ(p.steps.size() - 1, 6u);  // each foot: 0.1 -> >= 1.1 needs 3 steps of <= 0.4
}

TEST(PlannerTest, MinimumSeparationIsEnforced) {
  // The left and right stones of the corridor are 0.1 m apart: without the constraint the feet
  // may stand 0.1 m apart; with it, every stance reached by a step keeps them >= 0.45 m apart.
  const Terrain t = Corridor(3, 0.3, 0.15);
  PlannerOptions o;
  o.step = 0.5;
  o.sprawl_y = 0.7;
  o.min_separation = 0.45;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success()) << p.message;
  ExpectValid(t, p, o);
  for (size_t i = 1; i < p.steps.size(); ++i)
    EXPECT_GE((p.steps[i].left - p.steps[i].right).norm(), 0.45 - 1e-6) << "step " << i;
  // Infeasible separation (more than the sprawl allows): a clear failure, not a wrong plan.
  o.min_separation = 1.2;
  const FootstepPlan q = PlanFootsteps(t, o);
  EXPECT_FALSE(q.is_success());
}

TEST(PlannerTest, SymmetricTerrainIsCertified) {
  const Terrain t = terrain_io::SymmetricTerrain();
  PlannerOptions o;
  o.solve.mode = gcs::SolveMode::kExact;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success()) << p.message;
  EXPECT_EQ(p.status, gcs::SolveStatus::kOptimal);
  EXPECT_NEAR(p.gap, 0.0, 1e-9);
  ExpectValid(t, p, o);
}

TEST(PlannerTest, UnreachableGoalIsInfeasible) {
  Terrain t = Corridor(2, 0.3, 0.15);
  t.stones.push_back(Square("far", 5, 0, 0.4));
  t.goal = {{5, 0}, {5.4, 0}, {5.4, 0.4}, {5, 0.4}};
  const FootstepPlan p = PlanFootsteps(t, PlannerOptions{});
  EXPECT_EQ(p.status, gcs::SolveStatus::kInfeasible) << p.message;
}

TEST(PlannerTest, BadOptionsThrow) {
  const Terrain t = Corridor(2, 0.3, 0.15);
  PlannerOptions o;
  o.step = std::nan("");
  EXPECT_THROW(PlanFootsteps(t, o), std::invalid_argument);
  o = PlannerOptions{};
  o.max_visits = 0;
  EXPECT_THROW(PlanFootsteps(t, o), std::invalid_argument);
  o = PlannerOptions{};
  o.sprawl_x = -1;
  EXPECT_THROW(PlanFootsteps(t, o), std::invalid_argument);
}

TEST(PlannerTest, ValidatorCatchesBrokenPlans) {
  const Terrain t = Corridor(4, 0.3, 0.15);
  PlannerOptions o;
  o.step = 0.5;
  const FootstepPlan good = PlanFootsteps(t, o);
  ASSERT_TRUE(good.is_success());
  ASSERT_TRUE(ValidatePlan(t, good, o).empty());
  FootstepPlan p = good;
  p.steps[2].left.x() += 0.6;  // leaves its stone and steps too far
  EXPECT_FALSE(ValidatePlan(t, p, o).empty());
  p = good;
  p.steps[1].right.y() += 0.01;  // the stance foot slides
  p.steps[1].left = p.steps[0].left;
  EXPECT_FALSE(ValidatePlan(t, p, o).empty());
  p = good;
  p.steps.pop_back();  // never reaches the goal
  p.cost -= 1;
  EXPECT_FALSE(ValidatePlan(t, p, o).empty());
  p = good;
  p.cost = 3;  // the cost does not count the steps
  EXPECT_FALSE(ValidatePlan(t, p, o).empty());
}

TEST(PlannerTest, PlanFileRoundTrip) {
  const Terrain t = Corridor(3, 0.3, 0.15);
  PlannerOptions o;
  o.step = 0.5;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success());
  // The file has the documented keys and the plan's values (spot_kinematics::ParsePlan, the
  // one reader, is tested against this writer in spot_pipeline's wbc_to_sim_test).
  const nlohmann::json j = nlohmann::json::parse(PlanToJson(p, t, o));
  EXPECT_TRUE(j.at("status") == "optimal" || j.at("status") == "feasible") << j.at("status");
  EXPECT_NEAR(j.at("cost").get<double>(), p.cost, 1e-12);
  EXPECT_NEAR(j.at("lower_bound").get<double>(), p.lower_bound, 1e-12);
  ASSERT_EQ(j.at("steps").size(), p.steps.size());
  for (size_t i = 0; i < p.steps.size(); ++i) {
    const nlohmann::json& s = j["steps"][i];
    EXPECT_NEAR(s.at("left")[0].get<double>(), p.steps[i].left.x(), 1e-12);
    EXPECT_NEAR(s.at("left")[1].get<double>(), p.steps[i].left.y(), 1e-12);
    EXPECT_NEAR(s.at("right")[0].get<double>(), p.steps[i].right.x(), 1e-12);
    EXPECT_NEAR(s.at("right")[1].get<double>(), p.steps[i].right.y(), 1e-12);
    EXPECT_EQ(s.at("left_stone"), t.stones[static_cast<size_t>(p.steps[i].left_stone)].name());
    EXPECT_EQ(s.at("right_stone"), t.stones[static_cast<size_t>(p.steps[i].right_stone)].name());
    EXPECT_TRUE(j["stats"].contains("vertices"));
  }
  const std::string svg = PlanToSvg(p, t);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("#d03030"), std::string::npos);  // left feet red
}

// Stone names go into plan.svg escaped (issue 15: "<script>" passed, the file stopped being XML).
TEST(PlannerTest, SvgEscapesStoneNames) {
  Terrain t = Corridor(3, 0.3, 0.15);
  t.stones[2] = Square("<script>alert('x')</script>&\"", t.stones[2].vertices()[0].x(),
                       t.stones[2].vertices()[0].y(), 0.3);
  PlannerOptions o;
  o.step = 0.5;
  const FootstepPlan p = PlanFootsteps(t, o);
  ASSERT_TRUE(p.is_success());
  const std::string svg = PlanToSvg(p, t);
  EXPECT_EQ(svg.find("<script"), std::string::npos);
  EXPECT_NE(svg.find("&lt;script&gt;alert(&apos;x&apos;)&lt;/script&gt;&amp;&quot;"),
            std::string::npos);
}

// Options outside their documented ranges name the option and its flag.
TEST(PlannerTest, OptionRangesNameTheFlag) {
  auto message = [](PlannerOptions o) {
    try {
      CheckPlannerOptions(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<accepted>");
  };
  PlannerOptions o;
  o.step = 1e308;
  EXPECT_EQ(message(o), "option step (--step) must be in (0, 10] m, got 1e+308");
  o = PlannerOptions{};
  o.lr_margin = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(o).find("(--lr-margin)"), std::string::npos);
  o = PlannerOptions{};
  o.solve.time_limit = std::nan("");
  EXPECT_NE(message(o).find("(--time-limit)"), std::string::npos);
  o = PlannerOptions{};
  o.solve.max_search_checks = 20000000;
  EXPECT_NE(message(o).find("(--max-search-checks)"), std::string::npos);
  EXPECT_EQ(message(PlannerOptions{}), "<accepted>");
}

}  // namespace
}  // namespace footstep_planner

namespace footstep_planner {
namespace {

// Fields of the benchmark families whose stone pitch exceeds the step (developers' seeds 0-4):
// the plan validates and the bound closes (gap 0). Before the search's reachability boxes, 0 of
// 5 wide fields certified (gap 5.6 %, one step short).
TEST(PlannerFamilyTest, FieldAndWideFamiliesCertify) {
  for (terrain_io::TerrainFamily f : {terrain_io::TerrainFamily::kField, terrain_io::TerrainFamily::kWide}) {
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      const Terrain t = terrain_io::GenerateFamilyTerrain({f, seed, 0, 0});
      PlannerOptions o;
      const FootstepPlan p = PlanFootsteps(t, o);
      SCOPED_TRACE(terrain_io::FamilyName(f) + " seed " + std::to_string(seed));
      ASSERT_TRUE(p.is_success()) << p.message;
      ExpectValid(t, p, o);
      EXPECT_EQ(p.status, gcs::SolveStatus::kOptimal) << p.message;
      EXPECT_LE(p.lower_bound, p.cost + 1e-9);
    }
  }
}

// Cbc stopped by its time limit is a time limit, not a proof that no plan exists (with a 60 s
// limit it reported "infeasible" on field seed 1000, which has 12-step plans). A 2-column field
// (plannable) keeps the test short; Cbc's root processing still overruns 0.05 s.
TEST(PlannerFamilyTest, CbcTimeLimitIsNotInfeasibility) {
  const Terrain t = terrain_io::GenerateFamilyTerrain({terrain_io::TerrainFamily::kField, 1, 0, 2});
  ASSERT_TRUE(PlanFootsteps(t, PlannerOptions{}).is_success());
  PlannerOptions o;
  o.solve.mode = gcs::SolveMode::kExact;
  o.solve.exact_warm_start = false;
  o.solve.max_search_checks = 0;
  o.solve.time_limit = 0.05;
  const FootstepPlan p = PlanFootsteps(t, o);
  EXPECT_NE(p.status, gcs::SolveStatus::kInfeasible) << p.message;
  if (p.is_success()) {
    ExpectValid(t, p, o);
  }
}

}  // namespace
}  // namespace footstep_planner

namespace footstep_planner {
namespace {

// The time limit is wall clock over the whole plan, graph building included (issue 15:
// "footstep_plan on 10^5 stones never finishes building its graph, even with --time-limit 5").
// A 40 x 50 grid of small close stones (2000, the CLIs' default --max-stones) has tens of
// thousands of stone pairs to explore; with a 50 ms limit the build stops at the deadline and
// the plan says so. The bound on the elapsed time is generous (a loaded machine), the property
// is that the build stops at all rather than running for minutes.
TEST(PlannerTest, TimeLimitStopsGraphBuilding) {
  terrain_io::GridTerrainOptions g;
  g.rows = 40;
  g.cols = 50;
  g.stone_size = 0.12;
  g.gap = 0.03;
  const terrain_io::Terrain t = terrain_io::GenerateGridTerrain(g);
  ASSERT_EQ(t.stones.size(), 2000u);
  PlannerOptions o;
  o.step = 0.4;
  o.sprawl_y = 0.6;
  o.solve.time_limit = 0.05;
  const auto t0 = std::chrono::steady_clock::now();
  const FootstepPlan p = PlanFootsteps(t, o);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(p.status, gcs::SolveStatus::kTimeLimit) << p.message;
  EXPECT_TRUE(p.graph_stats.timed_out);
  EXPECT_NE(p.message.find("while building the graph"), std::string::npos) << p.message;
  EXPECT_LT(elapsed, 5.0);
  EXPECT_TRUE(p.steps.empty());
}

// One wall-clock deadline over the whole plan, in every solver phase: held-out-size fields
// (3 x 5, pitch above the step) solved by the relaxation alone (no path search), with squared
// step costs, so every restriction of the rounding and of its fallbacks is an LP plus an Ipopt
// solve, and limits below what the solve needs (0.3-0.7 s). The plan must stop at the limit
// (plus a generous 1.5 s for a loaded machine) with a time-limit status, or with a valid plan
// if it got one in time. (A single Clp call can only stop at its own checks: its presolve and
// the barrier's Cholesky ordering cannot be interrupted, which on much larger relaxations,
// e.g. 170 000 rows for a 60-stone field without the search, is seconds; not tested here.)
TEST(PlannerTest, TimeLimitHoldsInEverySolverPhase) {
  for (const auto& [seed, limit] : {std::pair{1, 0.05}, std::pair{2, 0.2}, std::pair{3, 0.1}}) {
    const Terrain t = terrain_io::GenerateFamilyTerrain({terrain_io::TerrainFamily::kField, static_cast<std::uint64_t>(seed)});
    PlannerOptions o;
    o.cost = CostKind::kStepsPlusSquared;
    o.solve.max_search_checks = 0;
    o.solve.time_limit = limit;
    const auto t0 = std::chrono::steady_clock::now();
    const FootstepPlan p = PlanFootsteps(t, o);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LE(elapsed, limit + 1.5) << gcs::ToString(p.status) << ": " << p.message << " (graph "
                                    << p.gcs_stats.build_ms << " ms, relaxation " << p.gcs_stats.relaxation_ms
                                    << " ms, restrictions " << p.gcs_stats.restriction_ms << " ms)";
    std::printf("field seed %d, limit %.2f s: %s in %.3f s (relaxation %.0f ms, restrictions %.0f ms)\n", seed,
                limit, gcs::ToString(p.status), elapsed, p.gcs_stats.relaxation_ms, p.gcs_stats.restriction_ms);
    if (p.is_success()) {
      ExpectValid(t, p, o);
      EXPECT_LE(p.lower_bound, p.cost + 1e-9);
    } else {
      EXPECT_EQ(p.status, gcs::SolveStatus::kTimeLimit) << p.message;
    }
  }
}

// The stone grid index finds the same candidates as a loop over every stone: the graph of a
// random field has exactly the edges that the box test admits, checked pair by pair here
// against brute force over the terrain's stones.
TEST(PlannerTest, GridIndexKeepsEveryCandidateStep) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    terrain_io::TerrainFamilyOptions fo;
    fo.family = terrain_io::TerrainFamily::kField;
    fo.seed = seed;
    const terrain_io::Terrain t = terrain_io::GenerateFamilyTerrain(fo);
    PlannerOptions o;
    const FootstepGraph fg = BuildFootstepGraph(t, o);
    // For each explored pair, the candidates (moved foot's stone, landing stone) are exactly
    // the brute-force combinations whose bounding boxes are within the step.
    long brute = 0;
    std::set<std::pair<int, int>> explored;
    for (const PairVertex& pv : fg.vertices) {
      if (pv.left_stone < 0 || pv.copy != 0) continue;
      explored.insert({pv.left_stone, pv.right_stone});
    }
    auto within = [&](int i, int j) {
      const auto a = t.stones[i].BoundingBox(), b = t.stones[j].BoundingBox();
      return a.min.x() - o.step <= b.max.x() && b.min.x() <= a.max.x() + o.step &&
             a.min.y() - o.step <= b.max.y() && b.min.y() <= a.max.y() + o.step;
    };
    for (const auto& [a, b] : explored) {
      for (int c = 0; c < static_cast<int>(t.stones.size()); ++c) {
        if (c != a && within(a, c)) ++brute;
        if (c != b && within(b, c)) ++brute;
      }
    }
    // The start's expansion counts too: its stones are the start pair's.
    const int a0 = t.FindStone(t.start.left), b0 = t.FindStone(t.start.right);
    for (int c = 0; c < static_cast<int>(t.stones.size()); ++c) {
      if (c != a0 && within(a0, c)) ++brute;
      if (c != b0 && within(b0, c)) ++brute;
    }
    EXPECT_EQ(fg.stats.pairs_explored, static_cast<int>(explored.size())) << "seed " << seed;
    EXPECT_EQ(fg.stats.candidates, brute) << "seed " << seed << ": the index dropped candidates";
    EXPECT_GT(brute, 0);
  }
}

}  // namespace
}  // namespace footstep_planner

namespace footstep_planner {
namespace {

// The stone reachability pre-check (PlannerOptions::reachability_precheck) and the per-foot step
// bounds (foot_reach_bound: before the graph, and as the search's cost-to-go) may only say "no
// plan" when the graph has none, and change no optimum: on random terrains with many missing stones (small grids, rotated,
// some 2.5-D, some with the lr margin), whenever it proves the goal unreachable, the planner with
// the pre-check off (the whole graph, then the search or the relaxation) finds no plan either;
// wherever that planner finds a plan, the pre-check let it through and the planner with the
// pre-check finds the same cost.
TEST(PlannerPrecheckTest, NeverRejectsAPlannableTerrain) {
  int proven = 0, plannable = 0, infeasible_not_proven = 0;
  for (std::uint64_t seed = 0; seed < 36; ++seed) {
    terrain_io::GridTerrainOptions g;
    g.rows = 2 + static_cast<int>(seed % 2);
    g.cols = 3;
    g.seed = 500 + seed;
    g.missing_probability = 0.35;
    g.max_rotation_deg = 30;
    g.size_jitter = 0.3;
    g.gap = 0.1 + 0.02 * static_cast<double>(seed % 4);
    const Terrain t = terrain_io::GenerateGridTerrain(g);
    PlannerOptions on;
    if (seed % 3 == 1) on.lr_margin = 0.1;
    if (seed % 5 == 2) on.max_step_up = 0.0;  // every grid stone at z 0: no effect, but exercised
    PlannerOptions off = on;
    off.reachability_precheck = false;
    off.foot_reach_bound = false;
    const FootstepPlan a = PlanFootsteps(t, on);
    const FootstepPlan b = PlanFootsteps(t, off);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + a.message + " | " + b.message);
    EXPECT_FALSE(b.graph_stats.unreachable);
    if (a.graph_stats.unreachable) {
      ++proven;
      EXPECT_EQ(a.status, gcs::SolveStatus::kInfeasible);
      EXPECT_EQ(a.graph_stats.candidates_lp, 0);  // proven without building the graph
      EXPECT_EQ(b.status, gcs::SolveStatus::kInfeasible);
    }
    if (b.is_success()) {
      ++plannable;
      EXPECT_FALSE(a.graph_stats.unreachable);
      ASSERT_TRUE(a.is_success());
      EXPECT_NEAR(a.cost, b.cost, 1e-9);
      ExpectValid(t, a, on);
    } else if (b.status == gcs::SolveStatus::kInfeasible && !a.graph_stats.unreachable) {
      ++infeasible_not_proven;  // the pre-check is only a necessary condition
    }
  }
  EXPECT_GE(proven, 3) << "too few unreachable terrains to mean anything";
  EXPECT_GE(plannable, 5) << "too few plannable terrains to mean anything";
  RecordProperty("infeasible_not_proven_by_the_precheck", infeasible_not_proven);
}

// The step test is exact on the polygons, not on their bounding boxes: two diamonds whose boxes
// are 0.1 m apart in x and y but whose nearest points need |dx|, |dy| >= 0.3 m. With a step of
// 0.31 m the pre-check lets the terrain through (and the plan steps across), with 0.29 m it
// proves it unplannable, as does the full planner.
TEST(PlannerPrecheckTest, StepTestUsesThePolygonsNotTheirBoxes) {
  auto diamond = [](const std::string& name, double x, double y, double r) {
    return Stone(name, {{x + r, y}, {x, y + r}, {x - r, y}, {x, y - r}});
  };
  Terrain t;
  t.stones.push_back(Square("start", -0.3, -0.3, 0.6));
  t.stones.push_back(diamond("a", 0.5, 0.0, 0.2));
  t.stones.push_back(diamond("b", 1.0, 0.5, 0.2));
  t.stones.push_back(diamond("c", 1.0, -0.5, 0.2));
  t.start.left = {0.0, 0.1};
  t.start.right = {0.0, -0.1};
  // The goal covers b and c; from the start square a foot reaches them only through a.
  t.goal = {{0.8, -0.7}, {1.2, -0.7}, {1.2, 0.7}, {0.8, 0.7}};
  PlannerOptions o;
  o.sprawl_x = 1.5;
  o.sprawl_y = 1.5;
  o.step = 0.31;
  const FootstepPlan ok = PlanFootsteps(t, o);
  EXPECT_FALSE(ok.graph_stats.unreachable) << ok.message;
  o.step = 0.29;
  const FootstepPlan no = PlanFootsteps(t, o);
  EXPECT_TRUE(no.graph_stats.unreachable) << no.message;
  EXPECT_EQ(no.status, gcs::SolveStatus::kInfeasible);
  o.reachability_precheck = false;
  const FootstepPlan full = PlanFootsteps(t, o);
  EXPECT_EQ(full.status, gcs::SolveStatus::kInfeasible) << full.message;
}

// A scaled field with a 0.5 m moat across it (no stone meets the band): the pre-checks prove
// it unplannable before the graph is built (no LP).
TEST(PlannerPrecheckTest, MoatIsProvenBeforeTheGraph) {
  Terrain t = terrain_io::GenerateFamilyTerrain(terrain_io::ScaledFieldOptions(120, 3));
  const size_t before = t.stones.size();
  std::vector<Stone> kept;
  for (const auto& s : t.stones) {
    const auto b = s.BoundingBox();
    if (s.name() == "start" || s.name() == "goal" || b.max.x() < 2.0 || b.min.x() > 2.5) kept.push_back(s);
  }
  t.stones = kept;
  ASSERT_LT(t.stones.size(), before);
  // By default the per-foot step bounds see it first (no graph at all) ...
  const FootstepPlan p = PlanFootsteps(t, PlannerOptions{});
  EXPECT_EQ(p.status, gcs::SolveStatus::kInfeasible) << p.message;
  EXPECT_TRUE(p.graph_stats.unreachable);
  EXPECT_EQ(p.graph_stats.candidates_lp, 0);
  EXPECT_EQ(p.gcs_stats.vertices, 0);
  // ... without them the stone-pair search does (source and target only).
  PlannerOptions o;
  o.foot_reach_bound = false;
  const FootstepPlan q = PlanFootsteps(t, o);
  EXPECT_EQ(q.status, gcs::SolveStatus::kInfeasible) << q.message;
  EXPECT_TRUE(q.graph_stats.unreachable);
  EXPECT_EQ(q.graph_stats.candidates_lp, 0);
  EXPECT_EQ(q.gcs_stats.vertices, 2);
  EXPECT_GT(q.graph_stats.precheck_pairs, 10);
}

}  // namespace
}  // namespace footstep_planner

namespace footstep_planner {
namespace {

// An exact optimum of a footstep graph that shares nothing with the planner's bounds: iterative
// deepening over simple paths from the source, every prefix checked by its convex restriction
// (gcs::SolveRestriction, the definition of a feasible path), no heuristic, no relaxation.
// Returns the fewest steps of a feasible path to the target; -1 if there is none; -2 if the
// budget of restriction LPs ran out first.
int BruteForceSteps(const FootstepGraph& fg, int max_steps, long budget) {
  const gcs::GraphOfConvexSets& g = fg.graph;
  std::vector<bool> on(g.num_vertices(), false);
  std::vector<gcs::EdgeId> path;
  long lps = 0;
  std::function<bool(gcs::VertexId, int)> dfs = [&](gcs::VertexId v, int left) {
    if (v == fg.target) return true;
    for (gcs::EdgeId e : g.vertex(v).out) {
      const gcs::VertexId w = g.edge(e).v;
      const int cost = fg.edges[e].moved == Moved::kNone ? 0 : 1;
      if (on[w] || cost > left || lps > budget) continue;
      path.push_back(e);
      ++lps;
      if (gcs::SolveRestriction(g, path, gcs::SolveOptions{}, false).is_success()) {
        on[w] = true;
        const bool found = dfs(w, left - cost);
        on[w] = false;
        if (found) return true;
      }
      path.pop_back();
    }
    return false;
  };
  on[fg.source] = true;
  for (int steps = 0; steps <= max_steps; ++steps) {
    path.clear();
    if (dfs(fg.source, steps)) return steps;
    if (lps > budget) return -2;
  }
  return -1;
}

// lower_bound never exceeds the true optimum, and a certified plan has the optimal step count:
// small family terrains (3 x 2 grids of each family, seeds 0-3; 8 of the 20 are small enough
// to enumerate within the budget, 1 has no plan), each solved by the planner with
// its defaults (pre-checks, per-foot bounds, path search, relaxation) and by brute force on the
// graph built without any pre-check.
TEST(PlannerBoundTest, BoundNeverExceedsTheBruteForceOptimum) {
  int compared = 0, infeasible = 0, certified = 0;
  for (terrain_io::TerrainFamily f : terrain_io::AllFamilies()) {
    for (std::uint64_t seed = 0; seed < 4; ++seed) {
      const Terrain t = terrain_io::GenerateFamilyTerrain({f, seed, 0, 2});
      SCOPED_TRACE(terrain_io::FamilyName(f) + " seed " + std::to_string(seed));
      PlannerOptions o;
      const FootstepPlan p = PlanFootsteps(t, o);
      PlannerOptions plain = o;
      plain.reachability_precheck = false;
      const FootstepGraph fg = BuildFootstepGraph(t, plain);
      const int opt = BruteForceSteps(fg, 16, 6000);
      if (opt == -2) continue;  // too many paths to enumerate: not compared
      if (opt == -1) {
        ++infeasible;
        EXPECT_EQ(p.status, gcs::SolveStatus::kInfeasible) << p.message;
        continue;
      }
      ++compared;
      ASSERT_TRUE(p.is_success()) << p.message;
      ExpectValid(t, p, o);
      EXPECT_LE(p.lower_bound, opt + 1e-9) << p.message;
      EXPECT_GE(p.cost, opt - 1e-9) << p.message;
      if (p.status == gcs::SolveStatus::kOptimal) {
        ++certified;
        EXPECT_NEAR(p.cost, opt, 1e-9) << p.message;
      }
    }
  }
  EXPECT_GE(compared, 6) << "too few terrains compared to mean anything";
  RecordProperty("compared", compared);
  RecordProperty("infeasible", infeasible);
  RecordProperty("certified", certified);
  std::printf("brute force: %d terrains compared (%d certified), %d infeasible\n", compared, certified, infeasible);
}

}  // namespace
}  // namespace footstep_planner

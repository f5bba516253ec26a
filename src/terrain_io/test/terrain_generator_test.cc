#include "terrain_io/terrain_generator.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "terrain_io/terrain_file.h"
#include "test_utilities.h"

namespace terrain_io {
namespace {

// The planner's limits (m): per-step swing-foot |dx|, |dy|, and |x_l - x_r|, |y_l - y_r|.
constexpr double kStep = 0.4;
constexpr double kSprawl = 0.5;

void ExpectDisjoint(const Terrain& t) {
  for (std::size_t i = 0; i < t.stones.size(); ++i) {
    for (std::size_t j = i + 1; j < t.stones.size(); ++j) {
      EXPECT_FALSE(test::InteriorsOverlap(t.stones[i], t.stones[j]))
          << t.stones[i].name() << " overlaps " << t.stones[j].name();
    }
  }
}

void ExpectValidStones(const Terrain& t) {
  for (const Stone& s : t.stones) {
    // Rebuilding from the vertices re-runs every check of the constructor.
    EXPECT_NO_THROW((void)Stone(s.name(), s.vertices(), s.z()));
    EXPECT_GT(s.Area(), Stone::kMinArea);
  }
  EXPECT_NO_THROW(ValidateTerrain(t));
}

GTEST_TEST(GridTerrainTest, DefaultOptions) {
  const GridTerrainOptions options;
  const Terrain t = GenerateGridTerrain(options);
  ASSERT_EQ(t.stones.size(), 18u);
  for (std::size_t i = 0; i < t.stones.size(); ++i) {
    EXPECT_EQ(t.stones[i].name(), "s" + std::to_string(i));
    EXPECT_NEAR(t.stones[i].Area(), 0.16, 1e-12);
  }
  ExpectValidStones(t);
  ExpectDisjoint(t);
  // Start: both feet on the middle stone of column 0, left at larger y.
  const int left = t.FindStone(t.start.left);
  const int right = t.FindStone(t.start.right);
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  EXPECT_NEAR(t.stones[left].Centroid().x(), 0.0, 1e-12);
  EXPECT_NEAR(t.stones[right].Centroid().x(), 0.0, 1e-12);
  EXPECT_GT(t.start.left.y(), t.start.right.y());
  // The goal covers the last column: every stone there lies inside it.
  const Stone goal("goal", t.goal);
  int in_goal = 0;
  for (const Stone& s : t.stones) {
    if (std::abs(s.Centroid().x() - 5 * 0.55) < 1e-9) {
      ++in_goal;
      for (const Eigen::Vector2d& v : s.vertices()) EXPECT_TRUE(goal.Contains(v));
    }
  }
  EXPECT_EQ(in_goal, 3);
  const std::optional<int> steps = test::PlanOnSamples(t, kStep, kSprawl, 0.05);
  ASSERT_TRUE(steps.has_value());
  EXPECT_GE(*steps, 10);
}

GTEST_TEST(GridTerrainTest, DeterministicPerSeed) {
  GridTerrainOptions options;
  options.rows = 4;
  options.cols = 8;
  options.max_rotation_deg = 25;
  options.size_jitter = 0.4;
  options.missing_probability = 0.3;
  options.seed = 1234;
  const std::string a = TerrainToJson(GenerateGridTerrain(options));
  EXPECT_EQ(a, TerrainToJson(GenerateGridTerrain(options)));
  options.seed = 1235;
  EXPECT_NE(a, TerrainToJson(GenerateGridTerrain(options)));
}

GTEST_TEST(GridTerrainTest, RandomFieldsAreValid) {
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    GridTerrainOptions options;
    options.rows = 1 + static_cast<int>(seed % 5);
    options.cols = 2 + static_cast<int>(seed % 7);
    options.gap = seed % 3 == 0 ? 0.0 : 0.1;
    options.max_rotation_deg = seed % 2 == 0 ? 0.0 : 45.0;
    options.size_jitter = 0.5;
    options.missing_probability = 0.5;
    options.shrink = seed % 4 == 0 ? 0.03 : 0.0;
    options.seed = seed;
    const Terrain t = GenerateGridTerrain(options);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ExpectValidStones(t);
    ExpectDisjoint(t);  // Stones fit their cells for every rotation.
    // Start stones are never missing: the feet are on a column-0 stone.
    const int left = t.FindStone(t.start.left);
    ASSERT_GE(left, 0);
    EXPECT_EQ(t.FindStone(t.start.right), left);
    EXPECT_LT(std::abs(t.stones[left].Centroid().x()), 1e-9);
    EXPECT_GT(t.start.left.y(), t.start.right.y());
    // Columns 0 and cols - 1 are complete.
    const double pitch = options.stone_size + options.gap;
    int first = 0;
    int last = 0;
    for (const Stone& s : t.stones) {
      first += std::abs(s.Centroid().x()) < 1e-9;
      last += std::abs(s.Centroid().x() - (options.cols - 1) * pitch) < 1e-9;
    }
    EXPECT_EQ(first, options.rows);
    EXPECT_EQ(last, options.rows);
  }
}

GTEST_TEST(GridTerrainTest, MissingProbabilityOneKeepsOnlyFirstAndLastColumns) {
  GridTerrainOptions options;
  options.missing_probability = 1.0;
  const Terrain t = GenerateGridTerrain(options);
  EXPECT_EQ(t.stones.size(), 6u);
  EXPECT_EQ(t.stones.back().name(), "s5");
}

GTEST_TEST(GridTerrainTest, ShrinkOption) {
  GridTerrainOptions options;
  options.shrink = 0.05;
  const Terrain t = GenerateGridTerrain(options);
  ASSERT_EQ(t.stones.size(), 18u);
  EXPECT_NEAR(t.stones[0].Area(), 0.3 * 0.3, 1e-12);
  options.shrink = 0.2;  // Everything vanishes, the start stone included.
  EXPECT_THROW((void)GenerateGridTerrain(options), std::invalid_argument);
}

GTEST_TEST(GridTerrainTest, HeightsMakeA25DTerrainWithoutChangingOutlines) {
  GridTerrainOptions options;
  options.max_rotation_deg = 30;
  options.missing_probability = 0.2;
  options.seed = 8;
  const Terrain flat = GenerateGridTerrain(options);
  options.max_height = 0.3;
  const Terrain stepped = GenerateGridTerrain(options);
  ASSERT_EQ(flat.stones.size(), stepped.stones.size());
  double lo = 1, hi = -1;
  for (std::size_t i = 0; i < flat.stones.size(); ++i) {
    EXPECT_EQ(flat.stones[i].vertices(), stepped.stones[i].vertices());
    EXPECT_EQ(flat.stones[i].z(), 0.0);
    lo = std::min(lo, stepped.stones[i].z());
    hi = std::max(hi, stepped.stones[i].z());
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 0.3);
  EXPECT_GT(hi - lo, 0.15);  // They really differ.
  EXPECT_EQ(stepped.start.left, flat.start.left);
  EXPECT_EQ(GenerateGridTerrain(options).stones[3].z(), stepped.stones[3].z());  // Seeded.
  options.max_height = -0.1;
  EXPECT_THROW((void)GenerateGridTerrain(options), std::invalid_argument);
}

GTEST_TEST(GridTerrainTest, RejectsBadOptions) {
  auto expect_bad = [](auto mutate, const std::string& part) {
    GridTerrainOptions options;
    mutate(options);
    try {
      (void)GenerateGridTerrain(options);
      ADD_FAILURE() << "no exception for " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_CONTAINS(std::string(e.what()), part);
    }
  };
  expect_bad([](GridTerrainOptions& o) { o.rows = 0; }, "rows = 0");
  expect_bad([](GridTerrainOptions& o) { o.cols = 1; }, "cols = 1");
  expect_bad([](GridTerrainOptions& o) { o.stone_size = 0; }, "stone_size");
  expect_bad([](GridTerrainOptions& o) { o.gap = -0.1; }, "gap = -0.1");
  expect_bad([](GridTerrainOptions& o) { o.gap = NAN; }, "gap");
  expect_bad([](GridTerrainOptions& o) { o.max_rotation_deg = 91; }, "max_rotation_deg");
  expect_bad([](GridTerrainOptions& o) { o.size_jitter = 1; }, "size_jitter");
  expect_bad([](GridTerrainOptions& o) { o.missing_probability = 1.5; }, "missing_probability");
  expect_bad([](GridTerrainOptions& o) { o.missing_probability = -0.1; },
             "missing_probability");
  expect_bad([](GridTerrainOptions& o) { o.shrink = -1; }, "shrink");
  expect_bad([](GridTerrainOptions& o) { o.rows = o.cols = 100000; }, "rows * cols");
}

GTEST_TEST(SymmetricTerrainTest, IsMirrorSymmetricAboutTheXAxis) {
  const Terrain t = SymmetricTerrain();
  ExpectValidStones(t);
  ExpectDisjoint(t);
  auto mirror = [](std::vector<Eigen::Vector2d> polygon) {
    for (Eigen::Vector2d& v : polygon) v.y() = -v.y();
    std::reverse(polygon.begin(), polygon.end());  // Back to CCW.
    return polygon;
  };
  std::set<std::string> matched;
  for (const Stone& s : t.stones) {
    const std::vector<Eigen::Vector2d> mirrored = mirror(s.vertices());
    bool found = false;
    for (const Stone& other : t.stones) {
      if (test::SamePolygon(mirrored, other.vertices(), 1e-12) && other.z() == s.z()) {
        found = true;
        matched.insert(other.name());
      }
    }
    EXPECT_TRUE(found) << "no mirror image of " << s.name();
  }
  EXPECT_EQ(matched.size(), t.stones.size());
  EXPECT_TRUE(test::SamePolygon(mirror(t.goal), t.goal, 1e-12));
  EXPECT_NEAR(t.start.left.x(), t.start.right.x(), 1e-12);
  EXPECT_NEAR(t.start.left.y(), -t.start.right.y(), 1e-12);
  EXPECT_GT(t.start.left.y(), 0.0);
  // Nothing within 0.2 m of the x axis between the start stone and the goal: a plan must take a
  // branch (the start feet stand 0.1 m off the axis).
  const double start_end = t.stones.front().BoundingBox().max.x();
  const double goal_begin = t.stones.back().BoundingBox().min.x();
  ASSERT_LT(start_end, goal_begin);
  for (const Stone& s : t.stones) {
    const BoundingBox2d box = s.BoundingBox();
    if (box.min.x() > start_end && box.max.x() < goal_begin) {
      EXPECT_GT(std::min(std::abs(box.min.y()), std::abs(box.max.y())), 0.2) << s.name();
    }
  }
  EXPECT_TRUE(test::PlanOnSamples(t, kStep, kSprawl, 0.05).has_value());
}

GTEST_TEST(DefaultTerrainTest, IsAValidPlannableDemo) {
  const Terrain t = DefaultTerrain();
  EXPECT_EQ(t.stones.size(), 15u);
  ExpectValidStones(t);
  ExpectDisjoint(t);
  // Start on the left, goal on the right.
  const Stone goal("goal", t.goal);
  EXPECT_LT(t.start.left.x(), 1.0);
  EXPECT_GT(goal.Centroid().x(), 3.0);
  EXPECT_GT(t.start.left.y(), t.start.right.y());
  const std::optional<int> steps = test::PlanOnSamples(t, kStep, kSprawl, 0.05);
  ASSERT_TRUE(steps.has_value());
  // The goal is out of reach of a few long strides: the stones matter.
  EXPECT_GE(*steps, 10);
  // Still plannable on the conservative terrain of the paper's small margin.
  EXPECT_TRUE(test::PlanOnSamples(ShrinkTerrain(t, 0.02), kStep, kSprawl, 0.05).has_value());
}

}  // namespace
}  // namespace terrain_io

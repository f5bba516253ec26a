#include "terrain_io/terrain.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "terrain_io/terrain_error.h"
#include "test_utilities.h"

namespace terrain_io {
namespace {

using Points = std::vector<Eigen::Vector2d>;

Points Rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

// Two stones side by side, feet on the first, goal on the second.
Terrain TwoStones() {
  Terrain t;
  t.stones.emplace_back("a", Rect(0, 0, 1, 1));
  t.stones.emplace_back("b", Rect(1.2, 0, 2, 0.5));
  t.start.left = {0.5, 0.6};
  t.start.right = {0.5, 0.4};
  t.goal = Rect(1.2, 0, 2, 1);
  return t;
}

std::string ErrorOf(const Terrain& t) {
  try {
    ValidateTerrain(t, "mem");
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.file(), "mem");
    return e.json_path() + " | " + e.problem() + " | " + e.what();
  }
  return "<no exception>";
}

GTEST_TEST(TerrainErrorTest, WhatIsFilePathProblem) {
  const TerrainError e("t.json", "/stones/3/polygon/2", "bad vertex");
  EXPECT_STREQ(e.what(), "t.json: /stones/3/polygon/2: bad vertex");
  EXPECT_EQ(e.file(), "t.json");
  EXPECT_EQ(e.json_path(), "/stones/3/polygon/2");
  EXPECT_EQ(e.problem(), "bad vertex");
  const TerrainError whole("t.json", "", "cannot open");
  EXPECT_STREQ(whole.what(), "t.json: cannot open");
  const std::runtime_error& base = whole;  // Catchable as std::runtime_error.
  EXPECT_STREQ(base.what(), "t.json: cannot open");
}

GTEST_TEST(TerrainTest, FindStoneAndBoundingBox) {
  const Terrain t = TwoStones();
  EXPECT_EQ(t.FindStone({0.5, 0.5}), 0);
  EXPECT_EQ(t.FindStone({1.5, 0.25}), 1);
  EXPECT_EQ(t.FindStone({1.1, 0.5}), -1);
  EXPECT_EQ(t.FindStone({1.1, 0.5}, 0.11), 0);  // Within tol of stone a.
  EXPECT_EQ(t.FindStone({1.5, 0.75}), -1);      // In the goal but on no stone.
  const BoundingBox2d box = t.BoundingBox();
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector2d(2, 1)));
  EXPECT_THROW((void)Terrain{}.BoundingBox(), std::invalid_argument);
}

GTEST_TEST(TerrainTest, Validate) {
  EXPECT_NO_THROW(ValidateTerrain(TwoStones()));
  Terrain t = TwoStones();
  t.stones.clear();
  EXPECT_CONTAINS(ErrorOf(t), "/stones | there are no stones");

  t = TwoStones();
  t.stones.emplace_back("a", Rect(5, 5, 6, 6));
  EXPECT_CONTAINS(ErrorOf(t), "/stones/2/name | duplicate stone name 'a'");

  t = TwoStones();
  t.stones.emplace_back("", Rect(5, 5, 6, 6));
  EXPECT_CONTAINS(ErrorOf(t), "/stones/2/name | stone name is empty");

  t = TwoStones();
  t.start.right = {1.1, 0.75};
  EXPECT_CONTAINS(ErrorOf(t), "/start/right | right foot (1.1, 0.75) is not on any stone");
  EXPECT_CONTAINS(ErrorOf(t), "nearest stone 'a' misses it by at least 0.1");

  t = TwoStones();
  t.start.left = {NAN, 0.5};
  EXPECT_CONTAINS(ErrorOf(t), "/start/left | left foot (nan, 0.5) is not finite");

  t = TwoStones();
  t.goal = {{0, 0}, {1, 0}};
  EXPECT_CONTAINS(ErrorOf(t), "/goal/polygon | goal polygon has 2 vertices");

  t = TwoStones();
  t.goal = {{1.2, 0}, {1.2, 1}, {2, 1}, {2, 0}};  // Clockwise.
  EXPECT_CONTAINS(ErrorOf(t), "/goal/polygon | goal polygon must be counter-clockwise");
}

GTEST_TEST(TerrainTest, ShrinkTerrain) {
  const Terrain t = TwoStones();
  // By 0.2 stone b (0.5 high) keeps 0.1 of height; the feet at y = 0.4, 0.6 stay on a.
  const Terrain shrunk = ShrinkTerrain(t, 0.2);
  ASSERT_EQ(shrunk.stones.size(), 2u);
  EXPECT_NEAR(shrunk.stones[0].Area(), 0.36, 1e-12);
  EXPECT_NEAR(shrunk.stones[1].Area(), 0.4 * 0.1, 1e-12);
  EXPECT_EQ(shrunk.goal, t.goal);
  // By 0.3, b vanishes and is dropped; a keeps its name.
  const Terrain dropped = ShrinkTerrain(t, 0.3);
  ASSERT_EQ(dropped.stones.size(), 1u);
  EXPECT_EQ(dropped.stones[0].name(), "a");
  // By 0.45 a is [0.45, 0.55]^2 and the feet (y = 0.4, 0.6) are off it.
  try {
    (void)ShrinkTerrain(t, 0.45);
    ADD_FAILURE() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.json_path(), "/start/left");
    EXPECT_CONTAINS(std::string(e.what()), "after shrinking the stones by 0.45 m");
  }
  // By 0.6 nothing is left.
  try {
    (void)ShrinkTerrain(t, 0.6);
    ADD_FAILURE() << "no exception";
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.json_path(), "/stones");
    EXPECT_CONTAINS(e.problem(), "no stone is left");
  }
  EXPECT_THROW((void)ShrinkTerrain(t, -1), std::invalid_argument);
}

}  // namespace
}  // namespace terrain_io

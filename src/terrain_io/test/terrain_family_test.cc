#include "terrain_io/terrain_family.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "test_utilities.h"

namespace terrain_io {
namespace {

// Every family, several seeds: valid terrains with disjoint stones inside the stated ranges.
GTEST_TEST(TerrainFamilyTest, RangesHoldOnEveryFamily) {
  for (TerrainFamily f : AllFamilies()) {
    const TerrainFamilyParameters p = FamilyParameters(f);
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      const Terrain t = GenerateFamilyTerrain({f, seed, 0, 0});
      SCOPED_TRACE(FamilyName(f) + " seed " + std::to_string(seed));
      EXPECT_NO_THROW(ValidateTerrain(t));
      ASSERT_GE(t.stones.size(), 2u);
      EXPECT_EQ(t.stones.front().name(), "start");
      EXPECT_EQ(t.stones.back().name(), "goal");
      // The start feet at (0.2, +-0.2) on the start platform.
      EXPECT_EQ(t.FindStone(t.start.left), 0);
      EXPECT_EQ(t.FindStone(t.start.right), 0);
      EXPECT_DOUBLE_EQ(t.start.left.x(), 0.2);
      EXPECT_DOUBLE_EQ(t.start.left.y(), 0.2);
      const int grid = static_cast<int>(t.stones.size()) - 2;
      EXPECT_LE(grid, p.rows * p.cols);
      for (std::size_t i = 0; i < t.stones.size(); ++i) {
        for (std::size_t j = i + 1; j < t.stones.size(); ++j) {
          EXPECT_FALSE(test::InteriorsOverlap(t.stones[i], t.stones[j]))
              << t.stones[i].name() << " overlaps " << t.stones[j].name();
        }
      }
      for (int k = 1; k <= grid; ++k) {
        const Stone& s = t.stones[k];
        EXPECT_LE(std::abs(s.z()), p.max_abs_height + 1e-12);
        // A stone is never larger than max_side x max_side, nor below half of min_side a side.
        EXPECT_LE(s.Area(), p.max_side * p.max_side + 1e-9);
        EXPECT_GE(s.Area(), 0.25 * p.min_side * p.min_side - 1e-9);
        // Its centre stays in its cell, moved by at most the jitter.
        const Eigen::Vector2d c = s.Centroid();
        const double cell_x = (c.x() - 0.37) / p.pitch - 0.5;
        EXPECT_LE(std::abs(cell_x - std::round(cell_x)) * p.pitch, p.jitter + 1e-9);
      }
    }
  }
}

GTEST_TEST(TerrainFamilyTest, SymmetricFamilyIsMirrorSymmetric) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const Terrain t = GenerateFamilyTerrain({TerrainFamily::kSymmetric, seed, 0, 0});
    for (const Stone& s : t.stones) {
      // The mirror image of every stone's centroid is the centroid of a stone at the same height.
      const Eigen::Vector2d m(s.Centroid().x(), -s.Centroid().y());
      bool found = false;
      for (const Stone& o : t.stones) {
        if ((o.Centroid() - m).norm() < 1e-9 && o.z() == s.z()) found = true;
      }
      EXPECT_TRUE(found) << "seed " << seed << ": no mirror image of " << s.name();
    }
    EXPECT_DOUBLE_EQ(t.start.left.y(), -t.start.right.y());
  }
}

GTEST_TEST(TerrainFamilyTest, SameSeedSameTerrainOtherSeedOtherTerrain) {
  const Terrain a = GenerateFamilyTerrain({TerrainFamily::kField, 7, 0, 0});
  const Terrain b = GenerateFamilyTerrain({TerrainFamily::kField, 7, 0, 0});
  const Terrain c = GenerateFamilyTerrain({TerrainFamily::kField, 8, 0, 0});
  ASSERT_EQ(a.stones.size(), b.stones.size());
  for (std::size_t i = 0; i < a.stones.size(); ++i) {
    EXPECT_EQ(a.stones[i].vertices(), b.stones[i].vertices());
  }
  bool differ = a.stones.size() != c.stones.size();
  for (std::size_t i = 0; !differ && i < a.stones.size(); ++i) {
    differ = a.stones[i].vertices() != c.stones[i].vertices();
  }
  EXPECT_TRUE(differ);
}

GTEST_TEST(TerrainFamilyTest, MissingShareIsNearFifteenPercent) {
  int cells = 0, stones = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const Terrain t = GenerateFamilyTerrain({TerrainFamily::kField, seed, 0, 0});
    cells += 15;
    stones += static_cast<int>(t.stones.size()) - 2;
  }
  // 3000 cells, 15 % missing (+ the few shrunk below the minimum): 2 550 +- 4 sigma (78).
  EXPECT_NEAR(stones, 2550, 100);
}

GTEST_TEST(TerrainFamilyTest, ScaledFieldsHaveAboutTheRequestedStoneCount) {
  for (int n : {30, 60, 120, 240, 480}) {
    const TerrainFamilyOptions o = ScaledFieldOptions(n, 1);
    const Terrain t = GenerateFamilyTerrain(o);
    EXPECT_NEAR(static_cast<double>(t.stones.size()), n, 0.15 * n) << n;
  }
  EXPECT_THROW((void)ScaledFieldOptions(2, 0), std::invalid_argument);
}

GTEST_TEST(TerrainFamilyTest, NamesRoundTripAndBadSizesThrow) {
  for (TerrainFamily f : AllFamilies()) EXPECT_EQ(ParseFamilyName(FamilyName(f)), f);
  EXPECT_FALSE(ParseFamilyName("spiral").has_value());
  EXPECT_THROW((void)GenerateFamilyTerrain({TerrainFamily::kField, 0, -1, 0}),
               std::invalid_argument);
  EXPECT_THROW((void)GenerateFamilyTerrain({TerrainFamily::kField, 0, 1000, 1000}),
               std::invalid_argument);
}

// Courses: a whole number of cells between the platforms (the last straight shortened), so the
// gap to the goal platform is the family's platform_gap, not up to a pitch more; the centreline
// ends at the goal platform's near edge and is written into the terrain.
TEST(CourseTerrain, WholeCellsBetweenThePlatforms) {
  const TerrainFamilyParameters p = FamilyParameters(TerrainFamily::kNarrow);
  for (const CourseShape shape : {CourseShape::kL, CourseShape::kS, CourseShape::kU}) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const Terrain t = GenerateCourseTerrain({shape, seed});
      ASSERT_GE(t.centerline.size(), 2u);
      double length = 0.0;
      for (std::size_t i = 0; i + 1 < t.centerline.size(); ++i) length += (t.centerline[i + 1] - t.centerline[i]).norm();
      const double cells = (length - 2.0 * p.platform_gap) / p.pitch;
      // Chords of the 1 cm samples of the arcs are shorter than the arcs by < 1e-5 relatively.
      EXPECT_NEAR(cells, std::round(cells), 2e-3) << CourseName(shape) << " seed " << seed << ": " << length;
      EXPECT_GE(std::round(cells), 8) << CourseName(shape);
      // The goal platform's near edge passes through the centreline's end.
      EXPECT_LT(t.stones.back().MaxViolation(t.centerline.back()), 1e-9) << CourseName(shape);
      EXPECT_EQ(t.stones.back().name(), "goal");
    }
  }
  // The L, radius 1: 0.8 + pi/2 + 0.8 = 3.17 m long before, 0.24 + 8 x 0.34 = 2.96 m now.
  const Terrain l = GenerateCourseTerrain({CourseShape::kL, 0});
  EXPECT_NEAR(l.centerline.back().y(), 1.0 + (2.96 - 0.8 - M_PI / 2), 1e-3);
}

}  // namespace
}  // namespace terrain_io

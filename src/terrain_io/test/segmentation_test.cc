#include "terrain_io/region_segmentation.h"

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "terrain_io/region_outline.h"
#include "test_utilities.h"

namespace terrain_io {
namespace {

// A height map from a picture: the first string is the top row (largest y). '.' is unknown,
// ' ' free, any other character a surface cell at heights.at(character).
HeightMap Picture(const std::vector<std::string>& rows, const std::map<char, double>& heights,
                  double res = 0.02) {
  const int ny = static_cast<int>(rows.size()), nx = static_cast<int>(rows[0].size());
  HeightMap m = MakeUnknownHeightMap(res, Eigen::Vector2d::Zero(), nx, ny);
  for (int r = 0; r < ny; ++r) {
    for (int x = 0; x < nx; ++x) {
      const char c = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
      const std::size_t i = m.index(x, ny - 1 - r);
      if (c == '.') continue;
      if (c == ' ') {
        m.state[i] = CellState::kFree;
        continue;
      }
      m.state[i] = CellState::kSurface;
      m.height[i] = heights.at(c);
    }
  }
  return m;
}

// A height map of a function on an n x n grid.
template <class F>
HeightMap Function(int n, double res, F f) {
  HeightMap m = MakeUnknownHeightMap(res, Eigen::Vector2d::Zero(), n, n);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      m.state[m.index(x, y)] = CellState::kSurface;
      m.height[m.index(x, y)] = f(m.CellCenter(x, y));
    }
  }
  return m;
}

SegmentationOptions NoMinimum() {
  SegmentationOptions o;
  o.min_region_area = 0;
  return o;
}

GTEST_TEST(SegmentationTest, StepsSplitRegionsAndSmallStepsDoNot) {
  const HeightMap m = Picture({"aaaabbbb", "aaaabbbb", "aaaacccc", "aaaacccc"},
                              {{'a', 0.0}, {'b', 0.2}, {'c', 0.03}});
  const Segmentation s = SegmentHeightMap(m, NoMinimum());
  ASSERT_EQ(s.regions.size(), 2u);  // a + c (0.03 < max_step), b.
  EXPECT_EQ(s.regions[0].cells.size(), 24u);
  EXPECT_NEAR(s.regions[0].mean_height, 8 * 0.03 / 24, 1e-12);
  EXPECT_DOUBLE_EQ(s.regions[0].min_height, 0.0);
  EXPECT_DOUBLE_EQ(s.regions[0].max_height, 0.03);
  EXPECT_EQ(s.regions[1].cells.size(), 8u);
  EXPECT_NEAR(s.regions[1].area, 8 * 0.02 * 0.02, 1e-15);
  EXPECT_EQ(s.stats.surface_cells, 32u);
  EXPECT_EQ(s.stats.walkable_cells, 32u);  // Edges next to the 0.2 m drop are flat.
  SegmentationOptions tight = NoMinimum();
  tight.max_step = 0.02;
  EXPECT_EQ(SegmentHeightMap(m, tight).regions.size(), 3u);
}

GTEST_TEST(SegmentationTest, SlopeLimit) {
  const double res = 0.02;
  for (const double deg : {5.0, 15.0, 35.0, 60.0}) {
    const double t = std::tan(deg * M_PI / 180.0);
    // Quantized to 1 cm, like a voxel map of 1 cm voxels.
    const HeightMap m = Function(30, res, [t](const Eigen::Vector2d& p) {
      return std::round(p.x() * t / 0.01) * 0.01;
    });
    SegmentationOptions o = NoMinimum();
    o.max_deviation = 10;  // Only the slope matters here.
    o.max_step = 0.06;
    const Segmentation s = SegmentHeightMap(m, o);
    if (deg < 25) {
      EXPECT_EQ(s.stats.steep_cells, 0u) << deg;
      EXPECT_EQ(s.regions.size(), 1u) << deg;
    } else {
      EXPECT_EQ(s.stats.walkable_cells, 0u) << deg;
      EXPECT_TRUE(s.regions.empty()) << deg;
    }
  }
}

GTEST_TEST(SegmentationTest, MaxDeviationCutsARampIntoBands) {
  // A 10 degree ramp over 1 m rises 17.6 cm: its cells cannot all be within 5 cm of one mean.
  const HeightMap m = Function(50, 0.02, [](const Eigen::Vector2d& p) {
    return p.x() * std::tan(10 * M_PI / 180);
  });
  const Segmentation s = SegmentHeightMap(m, NoMinimum());
  EXPECT_EQ(s.stats.walkable_cells, 2500u);
  ASSERT_GE(s.regions.size(), 2u);
  for (const Region& r : s.regions) {
    EXPECT_LT(r.max_height - r.min_height, 0.15);
    EXPECT_GE(r.mean_height, r.min_height);
    EXPECT_LE(r.mean_height, r.max_height);
  }
  SegmentationOptions loose = NoMinimum();
  loose.max_deviation = 1.0;
  EXPECT_EQ(SegmentHeightMap(m, loose).regions.size(), 1u);
}

GTEST_TEST(SegmentationTest, SmallRegionsAreDropped) {
  const HeightMap m = Picture({"aa  b", "aa   "}, {{'a', 0.0}, {'b', 0.0}});
  SegmentationOptions o;
  o.min_region_area = 3 * 0.02 * 0.02;
  const Segmentation s = SegmentHeightMap(m, o);
  ASSERT_EQ(s.regions.size(), 1u);
  EXPECT_EQ(s.stats.regions_dropped_small, 1u);
  EXPECT_EQ(s.stats.cells_dropped_small, 1u);
  EXPECT_EQ(s.labels[m.index(4, 1)], -1);
  EXPECT_EQ(s.labels[m.index(0, 0)], 0);
  EXPECT_NEAR(s.stats.largest_region_area, 4 * 0.0004, 1e-15);
}

GTEST_TEST(SegmentationTest, RejectsBadInput) {
  HeightMap m = Picture({"a"}, {{'a', 0.0}});
  SegmentationOptions o;
  o.max_slope_deg = 90;
  EXPECT_THROW((void)SegmentHeightMap(m, o), std::invalid_argument);
  o = {};
  o.slope_window = 0;
  EXPECT_THROW((void)SegmentHeightMap(m, o), std::invalid_argument);
  o = {};
  o.max_step = std::nan("");
  EXPECT_THROW((void)SegmentHeightMap(m, o), std::invalid_argument);
  m.height[0] = std::nan("");
  EXPECT_THROW((void)SegmentHeightMap(m), std::invalid_argument);
  m = Picture({"a"}, {{'a', 0.0}});
  m.height.push_back(0);
  EXPECT_THROW((void)SegmentHeightMap(m), std::invalid_argument);
}

// Counter-clockwise ring equality up to a cyclic shift, in cell units.
void ExpectRing(const std::vector<Eigen::Vector2d>& ring, std::vector<Eigen::Vector2d> cells,
                double res = 0.02) {
  for (Eigen::Vector2d& p : cells) p *= res;
  EXPECT_TRUE(test::SamePolygon(ring, cells, 1e-12)) << "ring has " << ring.size() << " vertices";
}

GTEST_TEST(RegionOutlineTest, SquareLAndHole) {
  {
    const HeightMap m = Picture({"a"}, {{'a', 0.0}});
    const Segmentation s = SegmentHeightMap(m, NoMinimum());
    const PolygonWithHoles p = RegionOutline(m, s, 0);
    ExpectRing(p.outer, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
    EXPECT_TRUE(p.holes.empty());
  }
  {
    const HeightMap m = Picture({"a  ", "aaa"}, {{'a', 0.0}});
    const Segmentation s = SegmentHeightMap(m, NoMinimum());
    const PolygonWithHoles p = RegionOutline(m, s, 0);
    ExpectRing(p.outer, {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 2}, {0, 2}});
    EXPECT_NEAR(Area(p), 4 * 0.0004, 1e-15);
  }
  {
    const HeightMap m = Picture({"aaa", "a a", "aaa"}, {{'a', 0.0}});
    const Segmentation s = SegmentHeightMap(m, NoMinimum());
    const PolygonWithHoles p = RegionOutline(m, s, 0);
    ExpectRing(p.outer, {{0, 0}, {3, 0}, {3, 3}, {0, 3}});
    ASSERT_EQ(p.holes.size(), 1u);
    ExpectRing(p.holes[0], {{1, 1}, {1, 2}, {2, 2}, {2, 1}});  // Clockwise.
    EXPECT_NEAR(Area(p), 8 * 0.0004, 1e-15);
  }
}

GTEST_TEST(RegionOutlineTest, DiagonalContactsGiveSimpleRings) {
  // The region touches itself diagonally at the point (2, 2): the enclosed free cell becomes a
  // hole that touches the outer ring at that point; the outer ring passes through it once.
  const HeightMap m = Picture({"aa  ", "a a ", "aaaa"}, {{'a', 0.0}});
  const Segmentation s = SegmentHeightMap(m, NoMinimum());
  ASSERT_EQ(s.regions.size(), 1u);
  const PolygonWithHoles p = RegionOutline(m, s, 0);
  EXPECT_NEAR(Area(p), 8 * 0.0004, 1e-15);
  ASSERT_EQ(p.holes.size(), 1u);
  ExpectRing(p.holes[0], {{1, 1}, {1, 2}, {2, 2}, {2, 1}});
  std::map<std::pair<long, long>, int> seen;
  for (const Eigen::Vector2d& v : p.outer) ++seen[{std::lround(v.x() / 0.02), std::lround(v.y() / 0.02)}];
  for (const auto& [point, count] : seen) EXPECT_EQ(count, 1) << point.first << "," << point.second;
  // Cells touching only at a corner are different regions (4-connectivity).
  const HeightMap d = Picture({" a", "a "}, {{'a', 0.0}});
  EXPECT_EQ(SegmentHeightMap(d, NoMinimum()).regions.size(), 2u);
  EXPECT_THROW((void)RegionOutline(d, SegmentHeightMap(d, NoMinimum()), 2), std::invalid_argument);
}

}  // namespace
}  // namespace terrain_io

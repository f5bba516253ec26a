#include "terrain_io/convex_decomposition.h"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry_test_utilities.h"
#include "terrain_io/region_outline.h"
#include "terrain_io/region_segmentation.h"
#include "terrain_io/stone.h"
#include "test_utilities.h"

namespace terrain_io {
namespace {

using test::InPolygon;
using test::IntersectionArea;
using test::UnionArea;

std::vector<std::vector<Eigen::Vector2d>> Vertices(const ConvexDecomposition& d) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  for (const ConvexPiece& p : d.pieces) out.push_back(p.vertices);
  return out;
}

// The contract of DecomposeConvex(): every piece is a valid convex polygon; the pieces cover the
// input; every piece shrunk by its concavity lies in the input (checked on a lattice of points).
void ExpectValidDecomposition(const PolygonWithHoles& input, const ConvexDecomposition& d,
                              double tolerance) {
  ASSERT_FALSE(d.pieces.empty());
  const double area = Area(input);
  EXPECT_NEAR(IntersectionArea(Vertices(d), input), area, 1e-6 * (1 + area)) << "cover";
  double part_areas = 0;
  for (const ConvexPiece& piece : d.pieces) {
    EXPECT_NO_THROW(Stone("piece", piece.vertices));
    EXPECT_GE(piece.concavity, 0.0);
    if (!d.part_limit_reached) {
      EXPECT_LE(piece.concavity, tolerance + 1e-12);
    }
    part_areas += piece.part_area;
    const Stone stone("piece", piece.vertices);
    const std::optional<Stone> inner = stone.Shrunk(piece.concavity);
    if (!inner) continue;
    const BoundingBox2d box = inner->BoundingBox();
    const double step = std::max(box.size().maxCoeff() / 25, 1e-3);
    for (double x = box.min.x(); x <= box.max.x(); x += step) {
      for (double y = box.min.y(); y <= box.max.y(); y += step) {
        const Eigen::Vector2d p(x, y);
        if (inner->Contains(p, 0)) {
          ASSERT_TRUE(InPolygon(input, p, 1e-6)) << p.transpose();
        }
      }
    }
  }
  EXPECT_NEAR(part_areas, area, 1e-6 * (1 + area)) << "the parts partition the input";
}

GTEST_TEST(ConvexDecompositionTest, ConvexInputIsOnePiece) {
  const PolygonWithHoles square{{{0, 0}, {1, 0}, {1, 1}, {0.5, 1}, {0, 1}}, {}};  // Collinear point.
  const ConvexDecomposition d = DecomposeConvex(square);
  ASSERT_EQ(d.pieces.size(), 1u);
  EXPECT_EQ(d.cuts, 0);
  EXPECT_EQ(d.pieces[0].concavity, 0.0);
  EXPECT_EQ(d.pieces[0].vertices.size(), 4u);  // The collinear point is gone.
  EXPECT_NEAR(d.pieces[0].part_area, 1.0, 1e-12);
}

GTEST_TEST(ConvexDecompositionTest, LShapeUShapeAndPlus) {
  const std::vector<PolygonWithHoles> shapes{
      {{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, {}},                          // L
      {{{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, {}},          // U
      {{{1, 0}, {2, 0}, {2, 1}, {3, 1}, {3, 2}, {2, 2}, {2, 3}, {1, 3}, {1, 2}, {0, 2},
        {0, 1}, {1, 1}},
       {}}};                                                                            // +
  const std::size_t expected[] = {2, 3, 3};
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const ConvexDecomposition d = DecomposeConvex(shapes[i]);
    ExpectValidDecomposition(shapes[i], d, 0.03);
    EXPECT_EQ(d.pieces.size(), expected[i]) << "shape " << i;
    for (const ConvexPiece& p : d.pieces) EXPECT_EQ(p.concavity, 0.0);
    // Lattice shapes are cut into rectangles that do not overlap.
    EXPECT_NEAR(UnionArea(Vertices(d)), Area(shapes[i]), 1e-9);
  }
}

GTEST_TEST(ConvexDecompositionTest, HolesAreAvoided) {
  const PolygonWithHoles frame{{{0, 0}, {3, 0}, {3, 2}, {0, 2}},
                               {{{1, 0.5}, {1, 1.5}, {2, 1.5}, {2, 0.5}},
                                {{2.2, 0.2}, {2.2, 0.4}, {2.4, 0.4}, {2.4, 0.2}}}};
  const ConvexDecomposition d = DecomposeConvex(frame);
  ExpectValidDecomposition(frame, d, 0.03);
  EXPECT_GE(d.cuts, 2);
  EXPECT_NEAR(UnionArea(Vertices(d)), Area(frame), 1e-5);
}

GTEST_TEST(ConvexDecompositionTest, StaircaseOfARotatedSquareIsOnePiece) {
  // Rasterize a square rotated by various angles at 2 cm and decompose its cell outline.
  double max_concavity = 0;
  for (double deg = 0; deg < 90; deg += 3) {
    const double a = deg * M_PI / 180, res = 0.02;
    std::vector<Eigen::Vector2d> square;
    for (const auto& c : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1)}) {
      const Eigen::Vector2d s = 0.17 * c;
      square.emplace_back(std::cos(a) * s.x() - std::sin(a) * s.y() + 0.013,
                          std::sin(a) * s.x() + std::cos(a) * s.y() - 0.007);
    }
    const Stone stone("s", square);
    HeightMap m = MakeUnknownHeightMap(res, Eigen::Vector2d(-0.3, -0.3), 30, 30);
    for (int y = 0; y < 30; ++y) {
      for (int x = 0; x < 30; ++x) {
        if (stone.Contains(m.CellCenter(x, y))) {
          m.state[m.index(x, y)] = CellState::kSurface;
          m.height[m.index(x, y)] = 0;
        }
      }
    }
    const Segmentation s = SegmentHeightMap(m);
    ASSERT_EQ(s.regions.size(), 1u);
    const PolygonWithHoles outline = RegionOutline(m, s, 0);
    ConvexDecompositionOptions o;
    o.concavity_tolerance = 1.5 * res;
    const ConvexDecomposition d = DecomposeConvex(outline, o);
    ExpectValidDecomposition(outline, d, o.concavity_tolerance);
    ASSERT_EQ(d.pieces.size(), 1u) << deg << " deg";
    EXPECT_GT(d.pieces[0].part_area, 0.95 * stone.Area());
    EXPECT_LE(d.pieces[0].concavity, 1.4 * res) << deg;
    max_concavity = std::max(max_concavity, d.pieces[0].concavity);
  }
  std::printf("deepest staircase pocket: %.4f m = %.2f cells\n", max_concavity, max_concavity / 0.02);
}

GTEST_TEST(ConvexDecompositionTest, RandomCellRegions) {
  // Random blobs of cells: unions of random rectangles, decomposed within one cell.
  std::mt19937 rng(11);
  const double res = 0.02;
  for (int trial = 0; trial < 25; ++trial) {
    HeightMap m = MakeUnknownHeightMap(res, Eigen::Vector2d::Zero(), 40, 40);
    std::uniform_int_distribution<int> pos(0, 30), len(3, 15);
    const int rects = 2 + trial % 5;
    for (int r = 0; r < rects; ++r) {
      const int x0 = pos(rng), y0 = pos(rng), w = len(rng), h = len(rng);
      for (int y = y0; y < std::min(40, y0 + h); ++y)
        for (int x = x0; x < std::min(40, x0 + w); ++x) {
          m.state[m.index(x, y)] = CellState::kSurface;
          m.height[m.index(x, y)] = 0;
        }
    }
    SegmentationOptions so;
    so.min_region_area = 0;
    const Segmentation s = SegmentHeightMap(m, so);
    for (std::size_t r = 0; r < s.regions.size(); ++r) {
      const PolygonWithHoles outline = RegionOutline(m, s, static_cast<int>(r));
      ConvexDecompositionOptions o;
      o.concavity_tolerance = res;
      const ConvexDecomposition d = DecomposeConvex(outline, o);
      ExpectValidDecomposition(outline, d, o.concavity_tolerance);
    }
  }
}

GTEST_TEST(ConvexDecompositionTest, PartLimitAndOptions) {
  // A comb with many teeth needs many parts; with max_parts 2 it stops early but stays valid.
  std::vector<Eigen::Vector2d> comb{{0, 0}, {10, 0}, {10, 1}};
  for (int t = 9; t >= 0; --t) {
    comb.emplace_back(t + 0.5, 1);
    comb.emplace_back(t + 0.5, 2);
    comb.emplace_back(t, 2);
    if (t > 0) comb.emplace_back(t, 1);
  }
  const PolygonWithHoles input{comb, {}};
  const ConvexDecomposition full = DecomposeConvex(input);
  ExpectValidDecomposition(input, full, 0.03);
  EXPECT_GE(full.pieces.size(), 10u);
  // A staircase needs one cut per step; with max_parts 2 it stops after the first.
  const PolygonWithHoles stairs{{{0, 0}, {5, 0}, {5, 1}, {4, 1}, {4, 2}, {3, 2}, {3, 3}, {2, 3},
                                 {2, 4}, {1, 4}, {1, 5}, {0, 5}},
                                {}};
  const ConvexDecomposition all_steps = DecomposeConvex(stairs);
  ExpectValidDecomposition(stairs, all_steps, 0.03);
  EXPECT_EQ(all_steps.pieces.size(), 5u);
  ConvexDecompositionOptions o;
  o.max_parts = 2;
  const ConvexDecomposition limited = DecomposeConvex(stairs, o);
  EXPECT_TRUE(limited.part_limit_reached);
  ExpectValidDecomposition(stairs, limited, 0.03);
  EXPECT_LT(limited.pieces.size(), 5u);
  double deepest = 0;
  for (const ConvexPiece& p : limited.pieces) deepest = std::max(deepest, p.concavity);
  EXPECT_GT(deepest, 0.5);  // A stair of steps left uncut: its hull has a deep pocket.
  o = {};
  o.concavity_tolerance = -1;
  EXPECT_THROW((void)DecomposeConvex(input, o), std::invalid_argument);
  o = {};
  o.max_parts = 0;
  EXPECT_THROW((void)DecomposeConvex(input, o), std::invalid_argument);
  EXPECT_THROW((void)DecomposeConvex(PolygonWithHoles{{{0, 0}, {1, 0}, {0, std::nan("")}}, {}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace terrain_io

#include "terrain_io/stone.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_utilities.h"

namespace terrain_io {
namespace {

using Points = std::vector<Eigen::Vector2d>;

constexpr double kPi = 3.14159265358979323846;

Points Square(double x0, double y0, double side) {
  return {{x0, y0}, {x0 + side, y0}, {x0 + side, y0 + side}, {x0, y0 + side}};
}

// The square of the given side centred at c, rotated by angle (CCW).
Points RotatedSquare(const Eigen::Vector2d& c, double side, double angle) {
  Points out;
  const double h = 0.5 * side;
  for (const auto& corner : {Eigen::Vector2d(-h, -h), Eigen::Vector2d(h, -h),
                             Eigen::Vector2d(h, h), Eigen::Vector2d(-h, h)}) {
    out.push_back(c + Eigen::Vector2d(std::cos(angle) * corner.x() - std::sin(angle) * corner.y(),
                                      std::sin(angle) * corner.x() + std::cos(angle) * corner.y()));
  }
  return out;
}

std::string ThrowMessage(const Points& polygon, double z = 0.0) {
  try {
    const Stone stone("bad", polygon, z);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

GTEST_TEST(StoneTest, HRepresentationMatchesVertices) {
  const Stone stone("pentagon", {{0, 0}, {2, -0.5}, {3, 1}, {1.5, 2.5}, {-0.5, 1.5}}, 0.25);
  ASSERT_EQ(stone.num_vertices(), 5);
  ASSERT_EQ(stone.A().rows(), 5);
  ASSERT_EQ(stone.A().cols(), 2);
  ASSERT_EQ(stone.b().size(), 5);
  EXPECT_EQ(stone.name(), "pentagon");
  EXPECT_EQ(stone.z(), 0.25);
  const int k = stone.num_vertices();
  for (int i = 0; i < k; ++i) {
    EXPECT_NEAR(stone.A().row(i).norm(), 1.0, 1e-15) << "row " << i;
    const Eigen::Vector2d& v = stone.vertices()[i];
    // Vertex i lies on edge i (which starts there) and on edge i - 1 (which ends there).
    EXPECT_NEAR(stone.A().row(i).dot(v), stone.b()(i), 1e-12);
    EXPECT_NEAR(stone.A().row((i + k - 1) % k).dot(v), stone.b()((i + k - 1) % k), 1e-12);
    // And satisfies every other inequality strictly.
    for (int j = 0; j < k; ++j) {
      if (j == i || j == (i + k - 1) % k) continue;
      EXPECT_LT(stone.A().row(j).dot(v), stone.b()(j) - 1e-6);
    }
  }
  EXPECT_LT(stone.MaxViolation(stone.Centroid()), -0.1);
  EXPECT_TRUE(stone.Contains(stone.Centroid(), -0.1));
}

GTEST_TEST(StoneTest, ClockwiseInputIsStoredCounterClockwise) {
  const Points cw{{0, 0}, {0, 1}, {1, 1}, {1, 0}};
  const Stone stone("cw", cw);
  EXPECT_TRUE(stone.vertices()[0].isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_TRUE(test::SamePolygon(stone.vertices(), Square(0, 0, 1), 0.0));
  EXPECT_DOUBLE_EQ(stone.Area(), 1.0);
  // Outward normals: the first edge (0,0)->(1,0) has normal (0,-1).
  EXPECT_TRUE(stone.A().row(0).isApprox(Eigen::RowVector2d(0, -1)));
}

GTEST_TEST(StoneTest, Contains) {
  const Stone stone("square", Square(0, 0, 1));
  EXPECT_TRUE(stone.Contains({0.5, 0.5}));
  EXPECT_TRUE(stone.Contains({0.0, 0.3}));   // On the boundary.
  EXPECT_TRUE(stone.Contains({1.0, 1.0}));   // A vertex.
  EXPECT_FALSE(stone.Contains({1.0 + 1e-6, 0.5}));
  EXPECT_TRUE(stone.Contains({1.0 + 1e-6, 0.5}, 1e-5));
  EXPECT_FALSE(stone.Contains({0.05, 0.5}, -0.1));  // Not 0.1 inside.
  EXPECT_TRUE(stone.Contains({0.2, 0.5}, -0.1));
  EXPECT_FALSE(stone.Contains({-3, 7}));
  EXPECT_NEAR(stone.MaxViolation({2, 0.5}), 1.0, 1e-15);
}

GTEST_TEST(StoneTest, AreaAndCentroidOfKnownShapes) {
  const Stone rectangle("r", {{1, 1}, {4, 1}, {4, 3}, {1, 3}});
  EXPECT_NEAR(rectangle.Area(), 6.0, 1e-14);
  EXPECT_TRUE(rectangle.Centroid().isApprox(Eigen::Vector2d(2.5, 2.0), 1e-14));

  const Stone triangle("t", {{0, 0}, {3, 0}, {0, 6}});
  EXPECT_NEAR(triangle.Area(), 9.0, 1e-14);
  EXPECT_TRUE(triangle.Centroid().isApprox(Eigen::Vector2d(1.0, 2.0), 1e-14));

  Points hexagon;
  for (int i = 0; i < 6; ++i) {
    hexagon.emplace_back(5 + 2 * std::cos(i * kPi / 3), -1 + 2 * std::sin(i * kPi / 3));
  }
  const Stone hex("h", hexagon);
  EXPECT_NEAR(hex.Area(), 1.5 * std::sqrt(3.0) * 4.0, 1e-12);
  EXPECT_TRUE(hex.Centroid().isApprox(Eigen::Vector2d(5, -1), 1e-12));

  const BoundingBox2d box = triangle.BoundingBox();
  EXPECT_TRUE(box.min.isApprox(Eigen::Vector2d(0, 0)));
  EXPECT_TRUE(box.max.isApprox(Eigen::Vector2d(3, 6)));
  EXPECT_TRUE(box.size().isApprox(Eigen::Vector2d(3, 6)));
}

GTEST_TEST(StoneTest, ShrinkSquareIsExactSmallerSquare) {
  const Stone stone("sq", Square(0, 0, 1), 0.5);
  const std::optional<Stone> shrunk = stone.Shrunk(0.1);
  ASSERT_TRUE(shrunk.has_value());
  EXPECT_EQ(shrunk->name(), "sq");
  EXPECT_EQ(shrunk->z(), 0.5);
  EXPECT_TRUE(test::SamePolygon(shrunk->vertices(), Square(0.1, 0.1, 0.8), 1e-15));
  EXPECT_NEAR(shrunk->Area(), 0.64, 1e-14);
}

GTEST_TEST(StoneTest, ShrinkRotatedSquareIsExactSmallerRotatedSquare) {
  const Eigen::Vector2d center(2.0, -1.0);
  for (const double angle : {0.1, kPi / 6, kPi / 4, 1.3}) {
    const Stone stone("rot", RotatedSquare(center, 1.0, angle));
    const std::optional<Stone> shrunk = stone.Shrunk(0.15);
    ASSERT_TRUE(shrunk.has_value());
    EXPECT_TRUE(test::SamePolygon(shrunk->vertices(), RotatedSquare(center, 0.7, angle), 1e-12))
        << "angle " << angle;
    EXPECT_NEAR(shrunk->Area(), 0.49, 1e-12);
  }
}

GTEST_TEST(StoneTest, ShrinkDropsEdgesThatBecomeRedundant) {
  // A unit square with its top-right corner cut off by the chamfer x + y <= 1.9. Shrunk by 0.25
  // the chamfer line no longer touches the result (that needs margin >= 0.1 / (2 - sqrt 2)).
  const Stone stone("chamfer", {{0, 0}, {1, 0}, {1, 0.9}, {0.9, 1}, {0, 1}});
  const std::optional<Stone> shrunk = stone.Shrunk(0.25);
  ASSERT_TRUE(shrunk.has_value());
  EXPECT_EQ(shrunk->num_vertices(), 4);
  EXPECT_TRUE(test::SamePolygon(shrunk->vertices(), Square(0.25, 0.25, 0.5), 1e-15));
  // Shrunk by less, the chamfer stays.
  const std::optional<Stone> slightly = stone.Shrunk(0.05);
  ASSERT_TRUE(slightly.has_value());
  EXPECT_EQ(slightly->num_vertices(), 5);
}

GTEST_TEST(StoneTest, ShrinkTriangleKeepsIncenter) {
  // Right triangle with legs 3, 4: inradius 1, incenter (1, 1).
  const Stone stone("tri", {{0, 0}, {4, 0}, {0, 3}});
  const std::optional<Stone> shrunk = stone.Shrunk(0.5);
  ASSERT_TRUE(shrunk.has_value());
  // A similar triangle scaled by 1/2 about the incenter.
  const Points expected{{0.5, 0.5}, {2.5, 0.5}, {0.5, 2.0}};
  EXPECT_TRUE(test::SamePolygon(shrunk->vertices(), expected, 1e-14));
  EXPECT_FALSE(stone.Shrunk(1.0).has_value());  // Exactly the inradius: a point.
}

GTEST_TEST(StoneTest, ShrinkToNothingIsNullopt) {
  const Stone stone("sq", Square(0, 0, 1));
  EXPECT_FALSE(stone.Shrunk(0.5).has_value());
  EXPECT_FALSE(stone.Shrunk(0.7).has_value());
  EXPECT_FALSE(stone.Shrunk(0.5 - 1e-7).has_value());  // Area 4e-14 < kMinArea.
  EXPECT_TRUE(stone.Shrunk(0.49).has_value());
  const Stone thin("thin", {{0, 0}, {10, 0}, {10, 0.2}, {0, 0.2}});
  EXPECT_FALSE(thin.Shrunk(0.1).has_value());
  EXPECT_TRUE(thin.Shrunk(0.0).has_value());
}

GTEST_TEST(StoneTest, ShrinkRejectsBadMargin) {
  const Stone stone("sq", Square(0, 0, 1));
  EXPECT_THROW((void)stone.Shrunk(-0.1), std::invalid_argument);
  EXPECT_THROW((void)stone.Shrunk(std::nan("")), std::invalid_argument);
}

GTEST_TEST(StoneTest, ShrinkRandomConvexPolygonsIsTheExactOffset) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    // Vertices on an ellipse at sorted random angles: convex.
    const int k = 3 + trial % 9;
    std::vector<double> angles;
    for (int i = 0; i < k; ++i) angles.push_back(2 * kPi * unit(rng));
    std::sort(angles.begin(), angles.end());
    Points polygon;
    const double rx = 0.3 + unit(rng);
    const double ry = 0.3 + unit(rng);
    for (const double a : angles) polygon.emplace_back(rx * std::cos(a), ry * std::sin(a));
    std::optional<Stone> stone;
    try {
      stone.emplace("random", polygon);
    } catch (const std::invalid_argument&) {
      continue;  // Nearly coincident angles.
    }
    const double margin = 0.2 * unit(rng);
    const std::optional<Stone> shrunk = stone->Shrunk(margin);
    if (!shrunk) continue;
    for (const Eigen::Vector2d& v : shrunk->vertices()) {
      // Every vertex is at least margin inside every original edge line ...
      EXPECT_LE((stone->A() * v - stone->b()).maxCoeff(), -margin + 1e-9);
      // ... and exactly margin inside two of them.
      const Eigen::VectorXd slack = stone->b() - stone->A() * v;
      EXPECT_GE(((slack.array() - margin).abs() < 1e-9).count(), 2) << "trial " << trial;
    }
    EXPECT_LT(shrunk->Area(), stone->Area());
  }
}

GTEST_TEST(StoneTest, RejectsBadPolygons) {
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1, 0}}), "at least 3");
  EXPECT_CONTAINS(ThrowMessage({}), "has 0 vertices");
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1, 0}, {1, std::nan("")}}), "not finite");
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1, 0}, {INFINITY, 1}}), "vertex 2");
  EXPECT_CONTAINS(ThrowMessage(Square(0, 0, 1), std::nan("")), "z = nan is not finite");
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1e300, 0}, {0, 1e300}}), "out of range");
  // Arrow head: vertex 3 is reflex.
  const std::string nonconvex = ThrowMessage({{0, 0}, {2, 0}, {2, 2}, {1, 0.5}, {0, 2}});
  EXPECT_CONTAINS(nonconvex, "not convex");
  EXPECT_CONTAINS(nonconvex, "vertex 3");
  EXPECT_CONTAINS(nonconvex, "'bad'");
  // All on a line.
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1, 1}, {2, 2}}), "degenerate");
  // Tiny area.
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1e-5, 0}, {0, 1e-5}}), "area");
  // Duplicate consecutive vertices.
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), "duplicate");
  // A collinear vertex in the middle of an edge is rejected, not removed.
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}}), "collinear");
  // Bow tie: zero signed area.
  EXPECT_CONTAINS(ThrowMessage({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), "degenerate");
  // Pentagram: every turn is a left turn, but it winds twice.
  Points star;
  for (int i = 0; i < 5; ++i) star.emplace_back(std::cos(i * 4 * kPi / 5), std::sin(i * 4 * kPi / 5));
  EXPECT_CONTAINS(ThrowMessage(star), "not simple");
}

GTEST_TEST(StoneTest, FromHalfplanes) {
  Eigen::MatrixXd A(5, 2);
  Eigen::VectorXd b(5);
  A << 1, 0, -2, 0, 0, 1, 0, -1, 1, 1;  // x <= 1, x >= 0, y <= 1, y >= 0, x + y <= 5 (redundant)
  b << 1, 0, 1, 0, 5;
  const Stone stone = StoneFromHalfplanes("hp", A, b, 0.1);
  EXPECT_EQ(stone.num_vertices(), 4);
  EXPECT_NEAR(stone.Area(), 1.0, 1e-12);
  EXPECT_EQ(stone.z(), 0.1);
  for (const Eigen::Vector2d& v : Square(0, 0, 1)) {
    bool found = false;
    for (const Eigen::Vector2d& w : stone.vertices()) found = found || (v - w).norm() < 1e-12;
    EXPECT_TRUE(found) << v.transpose();
  }
  Eigen::MatrixXd open(3, 2);
  open << 1, 0, -1, 0, 0, 1;
  EXPECT_THROW((void)StoneFromHalfplanes("open", open, Eigen::Vector3d(1, 1, 1)),
               std::invalid_argument);
  Eigen::MatrixXd empty(2, 2);
  empty << 1, 0, -1, 0;
  EXPECT_THROW((void)StoneFromHalfplanes("empty", empty, Eigen::Vector2d(-1, -1)),
               std::invalid_argument);
  EXPECT_THROW((void)StoneFromHalfplanes("size", A, Eigen::Vector2d(1, 1)),
               std::invalid_argument);
}

}  // namespace
}  // namespace terrain_io

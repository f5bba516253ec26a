#include "gcs_core/polytope.h"

#include <cmath>
#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

namespace gcs {
namespace {

TEST(PolytopeTest, BoxContainsAndFeasiblePoint) {
  const Polytope box = Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 1));
  EXPECT_EQ(box.dim(), 2);
  EXPECT_EQ(box.num_inequalities(), 4);
  EXPECT_TRUE(box.Contains(Eigen::Vector2d(1, 0.5)));
  EXPECT_TRUE(box.Contains(Eigen::Vector2d(2, 1)));
  EXPECT_FALSE(box.Contains(Eigen::Vector2d(2.1, 0.5)));
  const auto p = box.FeasiblePoint();
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(box.Contains(*p, 1e-9));
  EXPECT_FALSE(box.IsEmpty());
}

TEST(PolytopeTest, EmptySetDetected) {
  // x <= 0 and x >= 1.
  Eigen::MatrixXd A(2, 1);
  A << 1, -1;
  const Polytope empty(A, Eigen::Vector2d(0, -1));
  EXPECT_TRUE(empty.IsEmpty());
  // Equality outside the box.
  const Polytope box = Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  const Polytope line(Eigen::MatrixXd(0, 2), Eigen::VectorXd(0), Eigen::RowVector2d(1, 0), Eigen::VectorXd::Constant(1, 3.0));
  EXPECT_TRUE(box.Intersect(line).IsEmpty());
  EXPECT_FALSE(box.Intersect(Polytope::Point(Eigen::Vector2d(0.5, 0.5))).IsEmpty());
}

// Emptiness within a box (bound propagation, then an LP) agrees with the plain LP test of the set
// intersected with the box, on random polytopes in R^3 (rotated slabs, some empty).
TEST(PolytopeTest, EmptinessInABoxAgreesWithTheLp) {
  std::srand(7);
  auto u = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  int empty = 0, nonempty = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int m = 3 + trial % 6;
    Eigen::MatrixXd A(m, 3);
    Eigen::VectorXd b(m);
    for (int i = 0; i < m; ++i) {
      A.row(i) << u(), u(), u();
      b(i) = 0.6 * u();
    }
    const Eigen::Vector3d lo(u() - 0.5, u() - 0.5, u() - 0.5);
    const Eigen::Vector3d hi = lo + Eigen::Vector3d(0.2 + std::abs(u()), 0.2 + std::abs(u()), 0.2 + std::abs(u()));
    const Polytope set(A, b);
    const bool reference = set.Intersect(Polytope::Box(lo, hi)).IsEmpty();
    EXPECT_EQ(set.IsEmptyInBox(lo, hi), reference) << "trial " << trial;
    const auto x = set.FeasiblePointInBox(lo, hi);
    EXPECT_EQ(!x.has_value(), reference) << "trial " << trial;
    if (x) {
      EXPECT_TRUE(set.Contains(*x, 1e-7));
      EXPECT_TRUE((x->array() >= lo.array() - 1e-7).all() && (x->array() <= hi.array() + 1e-7).all());
    }
    (reference ? empty : nonempty) += 1;
  }
  EXPECT_GT(empty, 30);  // both outcomes occur often enough to mean something
  EXPECT_GT(nonempty, 30);
  EXPECT_THROW((void)Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)).IsEmptyInBox(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()),
               std::invalid_argument);
}

// The square |x| + |y| <= 1 (a 45-degree rotated box): its bounding box is [-1, 1]^2; an
// unbounded direction stays infinite; an empty set has none.
TEST(PolytopeTest, BoundingBox) {
  Eigen::MatrixXd A(4, 2);
  A << 1, 1, 1, -1, -1, 1, -1, -1;
  const auto box = Polytope(A, Eigen::Vector4d::Ones()).BoundingBox();
  ASSERT_TRUE(box.has_value());
  EXPECT_TRUE(box->first.isApprox(Eigen::Vector2d(-1, -1), 1e-9)) << box->first.transpose();
  EXPECT_TRUE(box->second.isApprox(Eigen::Vector2d(1, 1), 1e-9)) << box->second.transpose();
  // The half-plane x <= 2 with y on a line: x unbounded below, y fixed.
  const Polytope half(Eigen::RowVector2d(1, 0), Eigen::VectorXd::Constant(1, 2.0), Eigen::RowVector2d(0, 1),
                      Eigen::VectorXd::Constant(1, 0.5));
  const auto hb = half.BoundingBox();
  ASSERT_TRUE(hb.has_value());
  EXPECT_TRUE(std::isinf(hb->first(0)) && hb->first(0) < 0);
  EXPECT_NEAR(hb->second(0), 2.0, 1e-9);
  EXPECT_NEAR(hb->first(1), 0.5, 1e-9);
  EXPECT_NEAR(hb->second(1), 0.5, 1e-9);
  Eigen::MatrixXd E(2, 1);
  E << 1, -1;
  EXPECT_FALSE(Polytope(E, Eigen::Vector2d(0, -1)).BoundingBox().has_value());
}

// Rows that touch the set nowhere go (x + y <= 3, 2 x <= 2.5 in the unit box), facets stay (a
// duplicate facet too: it touches the set), and the set is unchanged: membership agrees on
// random points.
TEST(PolytopeTest, WithoutRedundantRowsKeepsTheSet) {
  Eigen::MatrixXd A(8, 2);
  A << 1, 0, 0, 1, -1, 0, 0, -1, 1, 1, 2, 0, 1, -1, 0, 2;
  Eigen::VectorXd b(8);
  // rows 4 and 5 are slack everywhere; row 6 (x - y <= 0.5) cuts a corner; row 7 repeats y <= 1
  b << 1, 1, 0, 0, 3, 2.5, 0.5, 2;
  const Polytope set(A, b);
  const Polytope reduced = set.WithoutRedundantRows();
  EXPECT_EQ(reduced.num_inequalities(), 6);
  std::srand(3);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector2d x(3.0 * std::rand() / RAND_MAX - 1.0, 3.0 * std::rand() / RAND_MAX - 1.0);
    EXPECT_EQ(set.Contains(x), reduced.Contains(x)) << x.transpose();
  }
  // Equalities are kept; an empty set comes back as it was.
  const Polytope line = set.Intersect(Polytope(Eigen::MatrixXd(0, 2), Eigen::VectorXd(0),
                                               Eigen::RowVector2d(1, 0), Eigen::VectorXd::Constant(1, 0.2)));
  EXPECT_EQ(line.WithoutRedundantRows().num_equalities(), 1);
  Eigen::MatrixXd E(3, 1);
  E << 1, -1, 1;
  EXPECT_EQ(Polytope(E, Eigen::Vector3d(0, -1, 5)).WithoutRedundantRows().num_inequalities(), 3);
}

TEST(PolytopeTest, ProductStacksBlocks) {
  const Polytope a = Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  const Polytope b = Polytope::Point(Eigen::Vector2d(5, 6));
  const Polytope ab = Polytope::Product(a, b);
  EXPECT_EQ(ab.dim(), 4);
  EXPECT_TRUE(ab.Contains(Eigen::Vector4d(0.5, 0.5, 5, 6)));
  EXPECT_FALSE(ab.Contains(Eigen::Vector4d(0.5, 0.5, 5, 6.1)));
  EXPECT_FALSE(ab.Contains(Eigen::Vector4d(1.5, 0.5, 5, 6)));
}

TEST(PolytopeTest, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Polytope(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Constant(3, 1.0)),
               std::invalid_argument);
  EXPECT_THROW(Polytope::Point(Eigen::Vector2d(nan, 0)), std::invalid_argument);
  EXPECT_THROW(Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector3d(1, 1, 1)), std::invalid_argument);
  try {
    Polytope(Eigen::MatrixXd::Identity(2, 2), Eigen::VectorXd::Constant(3, 1.0));
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 2, got 3"), std::string::npos) << e.what();
  }
  const Polytope box = Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1));
  EXPECT_THROW((void)box.Contains(Eigen::Vector3d(0, 0, 0)), std::invalid_argument);
  EXPECT_FALSE(box.Contains(Eigen::Vector2d(nan, 0.5)));
}

}  // namespace
}  // namespace gcs

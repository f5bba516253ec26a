#include "gcs_core/shortest_path.h"

#include <cmath>
#include <limits>
#include <tuple>

#include <gtest/gtest.h>

namespace gcs {
namespace {

Eigen::MatrixXd Diff2() {  // z = [x_u; x_v] in R^4  ->  x_v - x_u
  Eigen::MatrixXd M(2, 4);
  M << -1, 0, 1, 0, 0, -1, 0, 1;
  return M;
}

SolveOptions Mode(SolveMode m) {
  SolveOptions o;
  o.mode = m;
  return o;
}

// s(0,0) -> box [1,2]x[1,2] -> t(3,3), Euclidean length: the straight segment, 3 sqrt(2).
TEST(ShortestPathTest, SingleBoxEuclidean) {
  for (SolveMode mode : {SolveMode::kRelaxation, SolveMode::kExact}) {
    GraphOfConvexSets g;
    const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)), "s");
    const auto b = g.AddVertex(Polytope::Box(Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 2)), "b");
    const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(3, 3)), "t");
    g.AddEdgeCost(g.AddEdge(s, b), EdgeCost::Norm(Diff2()));
    g.AddEdgeCost(g.AddEdge(b, t), EdgeCost::Norm(Diff2()));
    const SolveResult r = SolveShortestPath(g, s, t, Mode(mode));
    ASSERT_TRUE(r.is_success()) << r.message;
    EXPECT_EQ(r.status, SolveStatus::kOptimal);
    EXPECT_NEAR(r.cost, 3 * std::sqrt(2.0), 1e-6);
    EXPECT_LE(r.lower_bound, r.cost + 1e-9);
    EXPECT_NEAR(r.lower_bound, 3 * std::sqrt(2.0), 1e-5);
    ASSERT_EQ(r.path.size(), 3u);
    EXPECT_NEAR(r.points[1].x(), r.points[1].y(), 1e-5);
  }
}

// s(0,0) -> box [1,2]x[-1,1] -> t(3,0), squared length: midpoint (1.5, 0), cost 4.5.
TEST(ShortestPathTest, SingleBoxSquared) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)));
  const auto b = g.AddVertex(Polytope::Box(Eigen::Vector2d(1, -1), Eigen::Vector2d(2, 1)));
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(3, 0)));
  g.AddEdgeCost(g.AddEdge(s, b), EdgeCost::SquaredNorm(Diff2()));
  g.AddEdgeCost(g.AddEdge(b, t), EdgeCost::SquaredNorm(Diff2()));
  SolveOptions o;
  o.max_search_checks = 0;  // the relaxation with its tangent cuts, not the path search
  const SolveResult r = SolveShortestPath(g, s, t, o);
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_NEAR(r.cost, 4.5, 1e-7);
  EXPECT_NEAR(r.lower_bound, 4.5, 1e-4);
  EXPECT_NEAR(r.points[1].x(), 1.5, 1e-6);
  EXPECT_NEAR(r.points[1].y(), 0.0, 1e-6);
  EXPECT_GT(r.stats.cut_rounds, 0);
}

// Two routes; the shorter one (through the upper box) must be chosen.
//        [a: y in [0.5,1]] 
//      /                  \ .
//  s(0,0)                  t(4,0)
//      \                  /
//        [b: y in [-3,-2]]
TEST(ShortestPathTest, PicksShorterRoute) {
  for (SolveMode mode : {SolveMode::kRelaxation, SolveMode::kExact}) {
    GraphOfConvexSets g;
    const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)), "s");
    const auto a = g.AddVertex(Polytope::Box(Eigen::Vector2d(1, 0.5), Eigen::Vector2d(3, 1)), "a");
    const auto b = g.AddVertex(Polytope::Box(Eigen::Vector2d(1, -3), Eigen::Vector2d(3, -2)), "b");
    const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(4, 0)), "t");
    for (auto [u, v] : {std::pair{s, a}, {a, t}, {s, b}, {b, t}})
      g.AddEdgeCost(g.AddEdge(u, v), EdgeCost::Norm(Diff2()));
    const SolveResult r = SolveShortestPath(g, s, t, Mode(mode));
    ASSERT_TRUE(r.is_success()) << r.message;
    ASSERT_EQ(r.path.size(), 3u);
    EXPECT_EQ(r.path[1], a);
    // Hand-solved: one point in a, at (2, 0.5): 2 * sqrt(4.25).
    EXPECT_NEAR(r.cost, 2 * std::sqrt(4.25), 1e-6);
    EXPECT_EQ(r.status, SolveStatus::kOptimal);
  }
}

// Drake's "Figure 9" symmetry: two mirror-image singletons merge into a box. The relaxation splits
// the flow 1/2 - 1/2 and is loose; rounding and the exact program both find the true optimum.
//           p1 (1, 2)
//         /           \ .
//  s (0,0)             box [2,3]x[-1,1] -- t (4,0)
//         \           /
//           p2 (1,-2)
TEST(ShortestPathTest, Figure9SymmetryIsLooseButSolved) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)), "s");
  const auto p1 = g.AddVertex(Polytope::Point(Eigen::Vector2d(1, 2)), "p1");
  const auto p2 = g.AddVertex(Polytope::Point(Eigen::Vector2d(1, -2)), "p2");
  const auto q = g.AddVertex(Polytope::Box(Eigen::Vector2d(2, -1), Eigen::Vector2d(3, 1)), "q");
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(4, 0)), "t");
  std::vector<EdgeId> es;
  for (auto [u, v] : {std::pair{s, p1}, {s, p2}, {p1, q}, {p2, q}, {q, t}}) {
    es.push_back(g.AddEdge(u, v));
    g.AddEdgeCost(es.back(), EdgeCost::SquaredNorm(Diff2()));
  }
  // Optimum through p1: 5 + min over x in q of |x - p1|^2 + |t - x|^2: x = midpoint (2.5, 1) clipped
  // to y <= 1, x = 2.5: 1.5^2 + 1 + 1.5^2 + 1 = 6.5. Total 11.5.
  const double optimum = 11.5;
  SolveOptions relax_only;
  relax_only.max_search_checks = 0;
  const SolveResult r = SolveShortestPath(g, s, t, relax_only);
  ASSERT_TRUE(r.is_success()) << r.message;
  // The tangent-cut outer approximation is exact only to cut_tolerance, so the split is 1/2 to 2e-3.
  EXPECT_NEAR(r.flows[es[0]], 0.5, 2e-3);
  EXPECT_NEAR(r.flows[es[1]], 0.5, 2e-3);
  EXPECT_NEAR(r.flows[es[4]], 1.0, 1e-6);
  EXPECT_NEAR(r.cost, optimum, 1e-6);
  EXPECT_LT(r.lower_bound, optimum - 0.1);  // loose
  EXPECT_EQ(r.status, SolveStatus::kFeasible);
  EXPECT_GT(r.gap, 0.01);

  const SolveResult x = SolveShortestPath(g, s, t, Mode(SolveMode::kExact));
  ASSERT_TRUE(x.is_success()) << x.message;
  EXPECT_EQ(x.status, SolveStatus::kOptimal) << x.message;
  EXPECT_NEAR(x.cost, optimum, 1e-6);
  EXPECT_NEAR(x.lower_bound, optimum, 1e-4);

  // The path search (default) enumerates both prefixes and proves the optimum outright: its
  // bound is the smallest exact cost of a complete path, not the relaxation's 1/2 split.
  const SolveResult d = SolveShortestPath(g, s, t);
  ASSERT_TRUE(d.is_success()) << d.message;
  EXPECT_EQ(d.status, SolveStatus::kOptimal) << d.message;
  EXPECT_TRUE(d.stats.search_settled);
  EXPECT_NEAR(d.cost, optimum, 1e-6);
  EXPECT_NEAR(d.lower_bound, optimum, 1e-6);  // both mirror routes cost 11.5
}

// Constant costs leave the points free: centering puts them deep inside their sets (up to the
// cap), still satisfying every edge constraint.
TEST(ShortestPathTest, CenteringMovesConstantCostPointsInside) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)), "s");
  const auto b = g.AddVertex(Polytope::Box(Eigen::Vector2d(0.5, -1), Eigen::Vector2d(2.5, 1)), "b");
  const auto t = g.AddVertex(Polytope::Box(Eigen::Vector2d(3, -1), Eigen::Vector2d(4, 1)), "t");
  // Steps of at most `d` in x and y between consecutive points: 2 into b, 1.5 into t.
  Eigen::MatrixXd A(4, 4);
  A << -1, 0, 1, 0, 1, 0, -1, 0, 0, -1, 0, 1, 0, 1, 0, -1;
  for (auto [u, v, d] : {std::tuple{s, b, 2.0}, {b, t, 1.5}}) {
    const auto e = g.AddEdge(u, v);
    g.AddEdgeConstraint(e, Polytope(A, Eigen::Vector4d::Constant(d)));
    g.AddEdgeCost(e, EdgeCost::Constant(1.0));
  }
  SolveOptions o;
  o.centering = 0.25;
  const SolveResult r = SolveShortestPath(g, s, t, o);
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.cost, 2.0, 1e-9);
  // Both points can be 0.25 inside their boxes at once (x_b in [1.75, 2], x_t in [3.25, 3.5]):
  // the maximum total margin puts them there.
  for (int i : {1, 2}) {
    const Polytope& set = g.vertex(r.path[i]).set;
    EXPECT_LE((set.A() * r.points[i] - set.b()).maxCoeff(), -0.25 + 1e-7) << "point " << i;
  }
  EXPECT_LE((r.points[2] - r.points[1]).cwiseAbs().maxCoeff(), 1.5 + 1e-7);
  EXPECT_LE((r.points[1] - r.points[0]).cwiseAbs().maxCoeff(), 2.0 + 1e-7);
}

// Integer step costs: the bound is rounded up, which certifies the rounded path.
TEST(ShortestPathTest, IntegralCostsCertifyByRounding) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)), "s");
  const auto p1 = g.AddVertex(Polytope::Point(Eigen::Vector2d(1, 2)), "p1");
  const auto p2 = g.AddVertex(Polytope::Point(Eigen::Vector2d(1, -2)), "p2");
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(2, 0)), "t");
  for (auto [u, v] : {std::pair{s, p1}, {s, p2}, {p1, t}, {p2, t}})
    g.AddEdgeCost(g.AddEdge(u, v), EdgeCost::Constant(1.0));
  const SolveResult r = SolveShortestPath(g, s, t);
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_DOUBLE_EQ(r.cost, 2.0);
  EXPECT_DOUBLE_EQ(r.lower_bound, 2.0);
}

// An edge constraint ||x_v - x_u||_inf <= 1 makes the direct edge infeasible.
TEST(ShortestPathTest, EdgeConstraintsAndInfeasibility) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)), "s");
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(3, 0)), "t");
  const auto e = g.AddEdge(s, t);
  Eigen::MatrixXd A(4, 4);
  A << Diff2(), -Diff2();
  g.AddEdgeConstraint(e, Polytope(A, Eigen::Vector4d::Ones()));
  for (SolveMode mode : {SolveMode::kRelaxation, SolveMode::kExact}) {
    const SolveResult r = SolveShortestPath(g, s, t, Mode(mode));
    EXPECT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
    EXPECT_FALSE(r.is_success());
  }
  // Add a stepping box in between: s -> m -> t with steps <= 1.5 in each coordinate... m in [1.4,1.6]
  const auto m = g.AddVertex(Polytope::Box(Eigen::Vector2d(1.4, -1), Eigen::Vector2d(1.6, 1)), "m");
  Eigen::MatrixXd A2(4, 4);
  A2 << Diff2(), -Diff2();
  for (auto [u, v] : {std::pair{s, m}, {m, t}}) {
    const auto k = g.AddEdge(u, v);
    g.AddEdgeConstraint(k, Polytope(A2, Eigen::Vector4d::Constant(1.6)));
    g.AddEdgeCost(k, EdgeCost::Constant(1.0));
  }
  const SolveResult r = SolveShortestPath(g, s, t);
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_EQ(r.path, (std::vector<VertexId>{s, m, t}));
  EXPECT_DOUBLE_EQ(r.cost, 2.0);
}

// A 1-D chain where every edge exists but the points do not chain: from s = 0 with steps of at
// most 0.4, stone a = [0.4, 0.5] lands on b = [0.85, 1.0] at most at 0.9, and the target
// [1.31, 1.5] needs b >= 0.91. The edge counts say s-a-b-t (3); the optimum takes a detour
// through d = [0.95, 1.05] (4 edges). The reachability boxes know it before any prefix LP: the
// search's first bound is already 4, so it settles with fewer checks than without them.
TEST(ShortestPathTest, ReachabilityBoxesSeeThatStepsDoNotChain) {
  GraphOfConvexSets g;
  auto interval = [](double lo, double hi) {
    return Polytope::Box(Eigen::VectorXd::Constant(1, lo), Eigen::VectorXd::Constant(1, hi));
  };
  const auto s = g.AddVertex(interval(0.0, 0.0), "s");
  const auto a = g.AddVertex(interval(0.4, 0.5), "a");
  const auto b = g.AddVertex(interval(0.85, 1.0), "b");
  const auto c = g.AddVertex(interval(0.6, 0.95), "c");
  const auto d = g.AddVertex(interval(0.95, 1.05), "d");
  const auto t = g.AddVertex(interval(1.31, 1.5), "t");
  Eigen::MatrixXd A(2, 2);
  A << -1, 1, 1, -1;
  for (auto [u, v] : {std::pair{s, a}, {a, b}, {b, t}, {a, c}, {c, d}, {b, d}, {d, t}}) {
    const auto e = g.AddEdge(u, v);
    g.AddEdgeConstraint(e, Polytope(A, Eigen::Vector2d::Constant(0.4)));
    g.AddEdgeCost(e, EdgeCost::Constant(1.0));
  }
  SolveOptions with;
  with.reach_after_checks = 0;  // the boxes first (by default only after 200 plain checks)
  SolveOptions without;
  without.reach_heuristic = false;
  const SolveResult r = SolveShortestPath(g, s, t, with);
  const SolveResult q = SolveShortestPath(g, s, t, without);
  for (const SolveResult* x : {&r, &q}) {
    ASSERT_EQ(x->status, SolveStatus::kOptimal) << x->message;
    EXPECT_DOUBLE_EQ(x->cost, 4.0);
    EXPECT_DOUBLE_EQ(x->lower_bound, 4.0);
    EXPECT_TRUE(x->stats.search_settled);
  }
  EXPECT_GT(r.stats.reach_levels, 0);
  EXPECT_EQ(q.stats.reach_levels, 0);
  EXPECT_LT(r.stats.search_checks, q.stats.search_checks);
}

TEST(ShortestPathTest, UnreachableTargetIsInfeasible) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)));
  const auto a = g.AddVertex(Polytope::Point(Eigen::Vector2d(1, 0)));
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(2, 0)));
  g.AddEdge(s, a);
  g.AddEdge(t, a);
  const SolveResult r = SolveShortestPath(g, s, t);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_NE(r.message.find("cannot be reached"), std::string::npos) << r.message;
}

// Restriction-only non-convex constraint ||x_b|| >= 0.5 (the paper's eq. 6).
TEST(ShortestPathTest, NonconvexConstraintInRestriction) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)));
  const auto b = g.AddVertex(Polytope::Box(Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, 1)));
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0.2)));
  const auto e1 = g.AddEdge(s, b), e2 = g.AddEdge(b, t);
  g.AddEdgeCost(e1, EdgeCost::SquaredNorm(Diff2()));
  g.AddEdgeCost(e2, EdgeCost::SquaredNorm(Diff2()));
  MinNormConstraint c;
  c.M = Eigen::MatrixXd::Zero(2, 4);
  c.M(0, 2) = 1;
  c.M(1, 3) = 1;  // picks x_b
  c.r = 0.5;
  g.AddEdgeNonconvexConstraint(e1, c);
  const SolveResult r = SolveShortestPath(g, s, t);
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_NEAR(r.points[1].norm(), 0.5, 1e-5);
  // Optimum on the circle towards t: x_b = (0, 0.5): 0.25 + 0.09.
  EXPECT_NEAR(r.cost, 0.34, 1e-5);
  EXPECT_LE(r.lower_bound, r.cost);
}

TEST(ShortestPathTest, TwoCyclesDoNotBreakIt) {
  // s -> a <-> b -> t with unit costs; a <-> b is a two-cycle.
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)));
  const auto a = g.AddVertex(Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)));
  const auto b = g.AddVertex(Polytope::Box(Eigen::Vector2d(1, 0), Eigen::Vector2d(2, 1)));
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(2, 0)));
  for (auto [u, v] : {std::pair{s, a}, {a, b}, {b, a}, {b, t}})
    g.AddEdgeCost(g.AddEdge(u, v), EdgeCost::SquaredNorm(Diff2()));
  for (bool cuts : {true, false}) {
    SolveOptions o;
    o.two_cycle_cuts = cuts;
    const SolveResult r = SolveShortestPath(g, s, t, o);
    ASSERT_TRUE(r.is_success()) << r.message;
    EXPECT_EQ(r.path, (std::vector<VertexId>{s, a, b, t}));
    EXPECT_NEAR(r.cost, 4.0 / 3.0, 1e-6);  // three equal steps of 2/3 along y = 0
  }
}

TEST(ShortestPathTest, PreprocessingRemovesUselessEdges) {
  // s -> a -> t, and a dead branch a -> d (d has no way out), plus t -> a (out of target).
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)));
  const auto a = g.AddVertex(Polytope::Box(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1)));
  const auto d = g.AddVertex(Polytope::Box(Eigen::Vector2d(5, 5), Eigen::Vector2d(6, 6)));
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector2d(1, 1)));
  const auto e_sa = g.AddEdge(s, a), e_at = g.AddEdge(a, t), e_ad = g.AddEdge(a, d), e_ta = g.AddEdge(t, a);
  const auto removable = PreprocessShortestPath(g, s, t);
  EXPECT_FALSE(removable[e_sa]);
  EXPECT_FALSE(removable[e_at]);
  EXPECT_TRUE(removable[e_ad]);
  EXPECT_TRUE(removable[e_ta]);
  SolveOptions o;
  o.preprocessing = true;
  const SolveResult r = SolveShortestPath(g, s, t, o);
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_EQ(r.stats.edges_used, 2);
}

TEST(ShortestPathTest, InvalidProblemsThrow) {
  GraphOfConvexSets g;
  const auto s = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)));
  const auto t = g.AddVertex(Polytope::Point(Eigen::Vector3d(0, 0, 0)));
  const auto e = g.AddEdge(s, t);
  EXPECT_THROW(g.AddEdgeConstraint(e, Polytope::Unconstrained(4)), std::invalid_argument);
  EXPECT_THROW(g.AddEdgeCost(e, EdgeCost::Norm(Eigen::MatrixXd::Identity(4, 4))), std::invalid_argument);
  EXPECT_THROW(g.AddEdge(s, s), std::invalid_argument);
  EXPECT_THROW(g.AddEdge(s, 7), std::invalid_argument);
  EXPECT_THROW(EdgeCost::Constant(-1.0), std::invalid_argument);
  EXPECT_THROW(EdgeCost::Constant(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(SolveShortestPath(g, s, s), std::invalid_argument);
  EXPECT_THROW(SolveShortestPath(g, s, 9), std::invalid_argument);
  SolveOptions bad;
  bad.max_rounded_paths = 0;
  EXPECT_THROW(SolveShortestPath(g, s, t, bad), std::invalid_argument);
  try {
    g.AddEdgeConstraint(e, Polytope::Unconstrained(4));
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("expected 5, got 4"), std::string::npos) << ex.what();
  }
  // An empty vertex set makes every path infeasible.
  GraphOfConvexSets h;
  Eigen::MatrixXd A(2, 1);
  A << 1, -1;
  const auto s2 = h.AddVertex(Polytope::Point(Eigen::VectorXd::Zero(1)));
  const auto m2 = h.AddVertex(Polytope(A, Eigen::Vector2d(0, -1)));  // empty
  const auto t2 = h.AddVertex(Polytope::Point(Eigen::VectorXd::Zero(1)));
  h.AddEdge(s2, m2);
  h.AddEdge(m2, t2);
  EXPECT_EQ(SolveShortestPath(h, s2, t2).status, SolveStatus::kInfeasible);
}

}  // namespace
}  // namespace gcs

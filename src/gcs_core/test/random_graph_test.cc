// Property tests on random graphs of boxes: bound <= exact <= rounded, and the exact program
// against brute-force enumeration of every simple path (each solved by its convex restriction).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "gcs_core/shortest_path.h"

namespace gcs {
namespace {

struct RandomProblem {
  GraphOfConvexSets g;
  VertexId s = 0, t = 0;
};

// The edge u -> v of a problem of MakeProblem's `kind` (costs and constraints below).
EdgeId AddRandomEdge(GraphOfConvexSets* g, VertexId u, VertexId v, int kind) {
  Eigen::MatrixXd D(2, 4);
  D << -1, 0, 1, 0, 0, -1, 0, 1;
  const EdgeId e = g->AddEdge(u, v);
  if (kind == 0) g->AddEdgeCost(e, EdgeCost::Norm(D));
  if (kind == 1) g->AddEdgeCost(e, EdgeCost::SquaredNorm(D));
  if (kind == 2) {
    Eigen::MatrixXd A(4, 4);
    A << D, -D;
    g->AddEdgeConstraint(e, Polytope(A, Eigen::Vector4d::Constant(1.6)));
    g->AddEdgeCost(e, EdgeCost::Constant(1.0));
  }
  return e;
}

// n boxes of side 0.3 in [0, 4] x [0, 2], source at (0,1), target at (4,1); each vertex gets edges
// to up to `deg` random others. kind 0: Euclidean; 1: squared; 2: unit steps with |dx|,|dy| <= 1.6.
RandomProblem MakeProblem(int n, int deg, int kind, unsigned seed) {
  RandomProblem p;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(0.3, 3.4), uy(0.0, 1.7);
  p.s = p.g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 1)), "s");
  for (int i = 0; i < n; ++i) {
    // y drawn first, then x, in two statements: the order of a constructor's arguments is
    // unspecified (gcc evaluates them right to left, clang left to right), and the instances
    // (hence the feasible counts the tests require) must not depend on the compiler.
    const double y = uy(rng);
    const double x = ux(rng);
    const Eigen::Vector2d lo(x, y);
    p.g.AddVertex(Polytope::Box(lo, lo + Eigen::Vector2d(0.3, 0.3)));
  }
  p.t = p.g.AddVertex(Polytope::Point(Eigen::Vector2d(4, 1)), "t");
  std::uniform_int_distribution<int> pick(0, n + 1);
  auto add = [&](VertexId u, VertexId v) { AddRandomEdge(&p.g, u, v, kind); };
  std::vector<std::vector<bool>> has(n + 2, std::vector<bool>(n + 2, false));
  for (VertexId u = 0; u < n + 1; ++u) {
    for (int k = 0; k < deg; ++k) {
      const VertexId v = pick(rng);
      if (v == u || v == p.s || has[u][v] || u == p.t) continue;
      has[u][v] = true;
      add(u, v);
    }
  }
  return p;
}

// Minimum over every simple s-t path of its restriction's cost (inf if none is feasible).
double BruteForce(const RandomProblem& p, int* feasible_paths) {
  double best = std::numeric_limits<double>::infinity();
  std::vector<bool> on(p.g.num_vertices(), false);
  std::vector<EdgeId> path;
  std::function<void(VertexId)> dfs = [&](VertexId v) {
    if (v == p.t) {
      const SolveResult r = SolveRestriction(p.g, path);
      if (r.is_success()) {
        ++*feasible_paths;
        best = std::min(best, r.cost);
      }
      return;
    }
    for (EdgeId e : p.g.vertex(v).out) {
      const VertexId w = p.g.edge(e).v;
      if (on[w]) continue;
      on[w] = true;
      path.push_back(e);
      dfs(w);
      path.pop_back();
      on[w] = false;
    }
  };
  on[p.s] = true;
  dfs(p.s);
  return best;
}

class RandomGraphTest : public ::testing::TestWithParam<int> {};

TEST_P(RandomGraphTest, BoundExactRoundedAndBruteForceAgree) {
  const int kind = GetParam();
  int checked = 0;
  for (unsigned seed = 0; seed < 12; ++seed) {
    const RandomProblem p = MakeProblem(7, 3, kind, 100 * kind + seed);
    int feasible = 0;
    const double brute = BruteForce(p, &feasible);
    SolveOptions ro;  // defaults: path search first, then relaxation + rounding if needed
    const SolveResult relax = SolveShortestPath(p.g, p.s, p.t, ro);
    SolveOptions po;  // the paper's method alone
    po.max_search_checks = 0;
    const SolveResult paper = SolveShortestPath(p.g, p.s, p.t, po);
    SolveOptions bo;  // a search cut short: its path and bound prune the relaxation's graph
    bo.max_search_checks = 4;
    const SolveResult both = SolveShortestPath(p.g, p.s, p.t, bo);
    SolveOptions xo;
    xo.mode = SolveMode::kExact;
    const SolveResult exact = SolveShortestPath(p.g, p.s, p.t, xo);
    if (!std::isfinite(brute)) {
      EXPECT_EQ(exact.status, SolveStatus::kInfeasible) << "seed " << seed << ": " << exact.message;
      EXPECT_FALSE(relax.is_success()) << "seed " << seed;
      EXPECT_FALSE(paper.is_success()) << "seed " << seed;
      EXPECT_FALSE(both.is_success()) << "seed " << seed;
      continue;
    }
    ++checked;
    ASSERT_TRUE(exact.is_success()) << "seed " << seed << ": " << exact.message;
    ASSERT_TRUE(relax.is_success()) << "seed " << seed << ": " << relax.message;
    const double tol = 1e-5 * (1.0 + std::abs(brute));
    EXPECT_EQ(exact.status, SolveStatus::kOptimal) << "seed " << seed << ": " << exact.message;
    EXPECT_NEAR(exact.cost, brute, tol) << "seed " << seed;
    EXPECT_LE(relax.lower_bound, brute + tol) << "seed " << seed;
    EXPECT_LE(exact.lower_bound, brute + tol) << "seed " << seed;
    EXPECT_GE(relax.cost, brute - tol) << "seed " << seed;
    for (const SolveResult* other : {&paper, &both}) {
      ASSERT_TRUE(other->is_success()) << "seed " << seed << ": " << other->message;
      EXPECT_LE(other->lower_bound, brute + tol) << "seed " << seed << ": " << other->message;
      EXPECT_GE(other->cost, brute - tol) << "seed " << seed;
      if (other->status == SolveStatus::kOptimal) {
        EXPECT_NEAR(other->cost, brute, tol) << "seed " << seed;
      }
    }
    // Unit step costs (kind 2): the search alone proves the optimum.
    if (kind == 2) {
      EXPECT_EQ(relax.status, SolveStatus::kOptimal) << "seed " << seed << ": " << relax.message;
      EXPECT_NEAR(relax.cost, brute, tol) << "seed " << seed;
    }
    if (relax.status == SolveStatus::kOptimal) {
      EXPECT_NEAR(relax.cost, brute, tol) << "seed " << seed;
    }
    // Every returned point lies in its set and every edge constraint holds.
    for (size_t i = 0; i < relax.path.size(); ++i)
      EXPECT_TRUE(p.g.vertex(relax.path[i]).set.Contains(relax.points[i], 1e-6));
    for (size_t i = 0; i < relax.path_edges.size(); ++i) {
      Eigen::VectorXd z(4);
      z << relax.points[i], relax.points[i + 1];
      for (const auto& c : p.g.edge(relax.path_edges[i]).constraints) EXPECT_TRUE(c.Contains(z, 1e-6));
      EXPECT_EQ(p.g.edge(relax.path_edges[i]).u, relax.path[i]);
    }
  }
  EXPECT_GE(checked, 3) << "too few feasible random instances to mean anything";
}

INSTANTIATE_TEST_SUITE_P(CostKinds, RandomGraphTest, ::testing::Values(0, 1, 2));

// The reachability boxes only bound: on random unit-step graphs (steps chained by |dx|, |dy| <=
// 1.6, where they change the search's keys) the default solve with them and without them both
// certify the brute-force optimum, and the bound is never above it.
TEST(RandomGraphReachTest, ReachabilityBoundNeverExceedsTheOptimum) {
  int checked = 0;
  for (unsigned seed = 0; seed < 40; ++seed) {
    const RandomProblem p = MakeProblem(9, 3, 2, 7000 + seed);
    int feasible = 0;
    const double brute = BruteForce(p, &feasible);
    SolveOptions with;
    with.reach_after_checks = 0;  // the boxes always (by default only after 200 plain checks)
    SolveOptions probed;          // the default: plain search first, the boxes if needed
    SolveOptions without;
    without.reach_heuristic = false;
    for (const SolveOptions* o : {&with, &probed, &without}) {
      const SolveResult r = SolveShortestPath(p.g, p.s, p.t, *o);
      if (!std::isfinite(brute)) {
        EXPECT_EQ(r.status, SolveStatus::kInfeasible) << "seed " << seed << ": " << r.message;
        continue;
      }
      ASSERT_EQ(r.status, SolveStatus::kOptimal) << "seed " << seed << ": " << r.message;
      EXPECT_NEAR(r.cost, brute, 1e-9) << "seed " << seed;
      EXPECT_LE(r.lower_bound, brute + 1e-9) << "seed " << seed;
      if (o == &with) {
        EXPECT_GT(r.stats.reach_levels, 0) << "seed " << seed;
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 10) << "too few feasible random instances to mean anything";
}

// The relaxation is one LP however it is written and solved: without the redundant rows or with
// them, stopped at the barrier's interior point or crossed over to a vertex, with the two-cycle
// cuts added when violated or all from the start, its value is the
// same (unit step costs: no tangent cuts, so nothing depends on the LP's solution path), and the
// bounds stay below the brute-force optimum. Each vertex set also carries a redundant row
// (x + y <= corner sum + 1) so that both kinds of dropped rows occur.
TEST(RandomGraphFormulationTest, RedundantRowsCrossoverAndLazyCutsLeaveTheRelaxationUnchanged) {
  int dropped = 0, compared = 0;
  for (unsigned seed = 0; seed < 12; ++seed) {
    RandomProblem p = MakeProblem(7, 3, 2, 200 + seed);
    GraphOfConvexSets g;
    for (VertexId v = 0; v < p.g.num_vertices(); ++v) {
      const Polytope& set = p.g.vertex(v).set;
      if (set.num_inequalities() != 4) {
        g.AddVertex(set);
        continue;
      }
      Eigen::MatrixXd A(5, 2);
      A << set.A(), Eigen::RowVector2d(1, 1);
      Eigen::VectorXd b(5);
      b << set.b(), set.b()(0) + set.b()(1) + 1.0;  // Box rows start with x <= hi_x, y <= hi_y
      g.AddVertex(Polytope(A, b));
    }
    for (EdgeId e = 0; e < p.g.num_edges(); ++e) {
      const Edge& ed = p.g.edge(e);
      const EdgeId f = g.AddEdge(ed.u, ed.v);
      for (const auto& c : ed.constraints) g.AddEdgeConstraint(f, c);
      for (const auto& c : ed.costs) g.AddEdgeCost(f, c);
    }
    int feasible = 0;
    const double brute = BruteForce({g, p.s, p.t}, &feasible);
    if (!std::isfinite(brute)) continue;
    SolveOptions a;  // defaults: redundant rows dropped, no crossover
    a.max_search_checks = 0;
    a.integral_cost_bound = false;
    SolveOptions b = a;
    b.drop_redundant_rows = false;
    b.relaxation_crossover = true;
    b.lazy_two_cycle_cuts = false;
    const SolveResult ra = SolveShortestPath(g, p.s, p.t, a);
    const SolveResult rb = SolveShortestPath(g, p.s, p.t, b);
    ASSERT_TRUE(ra.is_success()) << "seed " << seed << ": " << ra.message;
    ASSERT_TRUE(rb.is_success()) << "seed " << seed << ": " << rb.message;
    EXPECT_NEAR(ra.relaxation_cost, rb.relaxation_cost, 1e-6) << "seed " << seed;
    EXPECT_NEAR(ra.lower_bound, rb.lower_bound, 1e-6) << "seed " << seed;
    EXPECT_LE(ra.lower_bound, brute + 1e-9) << "seed " << seed;
    EXPECT_LT(ra.stats.lp_rows, rb.stats.lp_rows) << "seed " << seed;
    EXPECT_EQ(rb.stats.redundant_rows, 0);
    dropped += ra.stats.redundant_rows;
    ++compared;
  }
  EXPECT_GE(compared, 3);
  EXPECT_GT(dropped, 0);
}

}  // namespace
}  // namespace gcs

namespace gcs {
namespace {

// SolveOptions::cost_to_go: a caller's point-dependent admissible bound. On random unit-step
// graphs (every edge costs 1 and moves at most 1.6 in x and y, the target is the point (4, 1)),
// ceil(|4 - x| / 1.6) edges at least are left from x, so over a box the bound is that at its
// corner nearest the target. With it the solve still certifies the brute-force optimum, the
// bound never exceeds it, and it is used (called per prefix).
TEST(RandomGraphCostToGoTest, CallerBoundKeepsTheOptimumAndTheBoundValid) {
  int checked = 0;
  long calls = 0;
  for (unsigned seed = 0; seed < 30; ++seed) {
    const RandomProblem p = MakeProblem(9, 3, 2, 9100 + seed);
    int feasible = 0;
    const double brute = BruteForce(p, &feasible);
    SolveOptions o;
    const VertexId t = p.t;
    o.cost_to_go = [&calls, t](int v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
      ++calls;
      if (v == t) return 0.0;
      const double dx = std::max({0.0, 4.0 - hi(0), lo(0) - 4.0});
      const double dy = std::max({0.0, 1.0 - hi(1), lo(1) - 1.0});
      return std::max(1.0, std::ceil(std::max(dx, dy) / 1.6 - 1e-9));  // v != t: one edge at least
    };
    const SolveResult r = SolveShortestPath(p.g, p.s, p.t, o);
    if (!std::isfinite(brute)) {
      EXPECT_EQ(r.status, SolveStatus::kInfeasible) << "seed " << seed << ": " << r.message;
      continue;
    }
    ++checked;
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << "seed " << seed << ": " << r.message;
    EXPECT_NEAR(r.cost, brute, 1e-9) << "seed " << seed;
    EXPECT_LE(r.lower_bound, brute + 1e-9) << "seed " << seed;
  }
  EXPECT_GE(checked, 10) << "too few feasible random instances to mean anything";
  EXPECT_GT(calls, 0);
}

// Re-solves after random edits (a vertex removed, an edge removed, an edge added, a new vertex
// with edges), each warm-started from the previous solve of the same graph object, against a
// solve from scratch and brute force on the edited graph: the same optimum (the search certifies
// unit step costs; norm costs within 1e-5 relative), a bound never above the true optimum, and a
// path of live edges whose points satisfy the sets and constraints.
class WarmStartTest : public ::testing::TestWithParam<int> {};

TEST_P(WarmStartTest, ResolveAfterRandomEditsMatchesScratchAndBruteForce) {
  const int kind = GetParam();
  int compared = 0, incumbent_kept = 0, with_changes = 0, infeasible = 0;
  // Norm costs (kind 0) need relaxations and a slow brute force: fewer seeds.
  const unsigned seeds = kind == 2 ? 12 : 4;
  for (unsigned seed = 0; seed < seeds; ++seed) {
    RandomProblem p = MakeProblem(10, kind == 2 ? 5 : 3, kind, 7700 + 10 * kind + seed);
    std::mt19937 rng(seed);
    SolveResult last = SolveShortestPath(p.g, p.s, p.t, {});
    WarmStart ws = MakeWarmStart(p.g, p.s, p.t, last);  // before the edit
    for (int edit = 0; edit < 6; ++edit) {
      // A random edit: the kinds in turn, on random live elements (never s or t).
      std::vector<VertexId> inner;
      for (VertexId v = 0; v < p.g.num_vertices(); ++v)
        if (v != p.s && v != p.t && !p.g.vertex(v).removed) inner.push_back(v);
      std::vector<EdgeId> live;
      for (EdgeId e = 0; e < p.g.num_edges(); ++e)
        if (!p.g.edge(e).removed) live.push_back(e);
      auto any = [&](const auto& v) {
        return v[std::uniform_int_distribution<size_t>(0, v.size() - 1)(rng)];
      };
      std::vector<VertexId> tails = inner, heads = inner;
      tails.push_back(p.s);
      heads.push_back(p.t);
      const int what = edit % 4;
      if (what == 0 && !inner.empty()) {
        // Half the time a vertex of the last path: then the warm start's path is gone.
        VertexId v = any(inner);
        if (last.path.size() > 2 && rng() % 2 == 0) v = last.path[1 + rng() % (last.path.size() - 2)];
        p.g.RemoveVertex(v);
      } else if (what == 1 && !live.empty()) {
        EdgeId e = any(live);
        if (!last.path_edges.empty() && rng() % 2 == 0) e = any(last.path_edges);
        p.g.RemoveEdge(e);
      } else if (what == 2) {
        const VertexId u = any(tails), v = any(heads);
        if (u != v) AddRandomEdge(&p.g, u, v, kind);
      } else {
        std::uniform_real_distribution<double> ux(0.3, 3.4), uy(0.0, 1.7);
        // y drawn first, then x, in two statements: the order of a constructor's arguments is
        // unspecified (gcc evaluates them right to left, clang left to right), and the instances
        // (hence the feasible counts the tests require) must not depend on the compiler.
        const double y = uy(rng);
        const double x = ux(rng);
        const Eigen::Vector2d lo(x, y);
        const VertexId w = p.g.AddVertex(Polytope::Box(lo, lo + Eigen::Vector2d(0.3, 0.3)));
        for (int k = 0; k < 2; ++k) {
          AddRandomEdge(&p.g, any(tails), w, kind);
          AddRandomEdge(&p.g, w, any(heads), kind);
        }
      }
      SolveOptions warm;
      warm.warm_start = ws;
      const SolveResult r = SolveShortestPath(p.g, p.s, p.t, warm);
      const SolveResult scratch = SolveShortestPath(p.g, p.s, p.t, {});
      int feasible = 0;
      const double brute = BruteForce(p, &feasible);
      const std::string where =
          "seed " + std::to_string(seed) + " edit " + std::to_string(edit) + ": " + r.message;
      if (r.stats.warm_start_used == 2) ++incumbent_kept;
      if (r.stats.changed_edges > 0) ++with_changes;
      if (!std::isfinite(brute)) {
        EXPECT_EQ(r.status, SolveStatus::kInfeasible) << where;
        EXPECT_EQ(scratch.status, SolveStatus::kInfeasible) << where;
        ++infeasible;
      } else {
        ASSERT_TRUE(r.is_success()) << where;
        ASSERT_TRUE(scratch.is_success()) << where;
        const double tol = 1e-5 * (1.0 + std::abs(brute));
        EXPECT_LE(r.lower_bound, brute + tol) << where;
        EXPECT_GE(r.cost, brute - tol) << where;
        if (kind == 2) {
          EXPECT_EQ(r.status, SolveStatus::kOptimal) << where;
        }
        if (r.status == SolveStatus::kOptimal) {
          EXPECT_NEAR(r.cost, brute, tol) << where;
        }
        if (r.status == SolveStatus::kOptimal && scratch.status == SolveStatus::kOptimal) {
          EXPECT_NEAR(r.cost, scratch.cost, tol) << where;
          ++compared;
        }
        ASSERT_EQ(r.points.size(), r.path.size()) << where;
        for (size_t k = 0; k < r.path_edges.size(); ++k) {
          const Edge& ed = p.g.edge(r.path_edges[k]);
          EXPECT_FALSE(ed.removed) << where;
          EXPECT_EQ(ed.u, r.path[k]) << where;
          Eigen::VectorXd z(4);
          z << r.points[k], r.points[k + 1];
          for (const auto& c : ed.constraints) EXPECT_TRUE(c.Contains(z, 1e-6)) << where;
        }
        for (size_t k = 0; k < r.path.size(); ++k)
          EXPECT_TRUE(p.g.vertex(r.path[k]).set.Contains(r.points[k], 1e-6)) << where;
      }
      last = r;
      ws = MakeWarmStart(p.g, p.s, p.t, last);
    }
  }
  // The cases that matter occurred: proofs compared, the old path reused, new edges priced.
  EXPECT_GE(compared, kind == 2 ? 20 : 6);
  EXPECT_GE(incumbent_kept, 3);
  EXPECT_GE(with_changes, 3);
  std::printf("kind %d: %d compared with scratch, %d kept the old path, %d with new edges, %d infeasible\n",
              kind, compared, incumbent_kept, with_changes, infeasible);
  RecordProperty("infeasible", infeasible);
}

INSTANTIATE_TEST_SUITE_P(CostKinds, WarmStartTest, ::testing::Values(0, 2));

// Removal keeps ids, takes the edges out of the adjacency lists, and counts as a change; edits
// on removed elements are refused with a message naming them.
TEST(GraphEditTest, RemovalKeepsIdsAndBumpsTheRevision) {
  GraphOfConvexSets g;
  const VertexId a = g.AddVertex(Polytope::Point(Eigen::Vector2d(0, 0)));
  const VertexId b = g.AddVertex(Polytope::Point(Eigen::Vector2d(1, 0)));
  const VertexId c = g.AddVertex(Polytope::Point(Eigen::Vector2d(2, 0)));
  const EdgeId ab = g.AddEdge(a, b), bc = g.AddEdge(b, c), ac = g.AddEdge(a, c);
  const std::uint64_t r0 = g.revision();
  EXPECT_EQ(g.edge(ac).revision, r0);
  g.AddEdgeCost(ab, EdgeCost::Constant(1.0));
  EXPECT_GT(g.edge(ab).revision, r0);
  EXPECT_LT(g.edge(bc).revision, g.edge(ab).revision);
  g.RemoveVertex(b);
  EXPECT_GT(g.revision(), g.edge(ab).revision);
  EXPECT_TRUE(g.vertex(b).removed);
  EXPECT_TRUE(g.edge(ab).removed);
  EXPECT_TRUE(g.edge(bc).removed);
  EXPECT_FALSE(g.edge(ac).removed);
  EXPECT_EQ(g.num_edges(), 3);
  EXPECT_EQ(g.num_live_edges(), 1);
  EXPECT_EQ(g.vertex(a).out, std::vector<EdgeId>{ac});
  EXPECT_EQ(g.vertex(c).in, std::vector<EdgeId>{ac});
  EXPECT_TRUE(g.vertex(b).in.empty() && g.vertex(b).out.empty());
  const std::uint64_t r1 = g.revision();
  g.RemoveVertex(b);  // again: nothing
  g.RemoveEdge(ab);
  EXPECT_EQ(g.revision(), r1);
  try {
    g.AddEdge(a, b);
    ADD_FAILURE() << "AddEdge to a removed vertex did not throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1 is removed"), std::string::npos) << e.what();
  }
  EXPECT_THROW(g.AddEdgeCost(bc, EdgeCost::Constant(1.0)), std::invalid_argument);
  EXPECT_THROW(g.RemoveEdge(7), std::invalid_argument);
  EXPECT_THROW(g.RemoveVertex(-1), std::invalid_argument);
  EXPECT_THROW((void)SolveRestriction(g, {ab, bc}), std::invalid_argument);
  // The removed path is gone, the direct edge remains.
  const SolveResult r = SolveShortestPath(g, a, c, {});
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_EQ(r.path_edges, std::vector<EdgeId>{ac});
}

// A warm start made for another source or target, or for a later revision, is ignored; one of
// the same graph unchanged proves the same result.
TEST(GraphEditTest, ForeignWarmStartIsIgnored) {
  const RandomProblem p = MakeProblem(7, 3, 2, 4242);
  const SolveResult r = SolveShortestPath(p.g, p.s, p.t, {});
  SolveOptions o;
  o.warm_start = MakeWarmStart(p.g, p.s, p.t, r);
  o.warm_start->target = p.s + 1;
  EXPECT_EQ(SolveShortestPath(p.g, p.s, p.t, o).stats.warm_start_used, 0);
  o.warm_start = MakeWarmStart(p.g, p.s, p.t, r);
  o.warm_start->revision = p.g.revision() + 1;
  EXPECT_EQ(SolveShortestPath(p.g, p.s, p.t, o).stats.warm_start_used, 0);
  o.warm_start = MakeWarmStart(p.g, p.s, p.t, r);
  const SolveResult again = SolveShortestPath(p.g, p.s, p.t, o);
  EXPECT_GE(again.stats.warm_start_used, 1);
  EXPECT_EQ(again.stats.changed_edges, 0);
  EXPECT_EQ(again.status, r.status);
  if (r.is_success()) {
    EXPECT_NEAR(again.cost, r.cost, 1e-9);
  }
}

}  // namespace
}  // namespace gcs

// Wall-clock deadlines in every phase of SolveShortestPath (issue 15 item 3, issue 16): a
// problem whose relaxation is feasible but whose every sampled path is not, so the solve goes
// through the rounding's fallbacks (the feasibility-guided searches, then the exact program),
// each step of which is an LP plus an Ipopt restriction. Before the deadline was checked there,
// a 0.4 s limit ran for many seconds; the test asks for a time-limit status within the limit
// plus a generous tolerance (1.5 s: the machine is shared, and one Clp or Ipopt call may run
// a little past the limit before its own check), not for any speed.

#include <chrono>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "gcs_core/shortest_path.h"

namespace gcs {
namespace {

// 1-D points. k gadgets in series: from hub h_{i-1} to a_i (x - 1) or b_i (x + 1), then to h_i
// (the same x). The last hub goes to t = [-0.5, 0.5] with x unchanged: every path through the
// gadgets ends at an odd integer (k odd), so none reaches t, but the relaxation's half flows
// average to 0 and are feasible. A costly detour s -> c -> t is the only path. Squared-norm
// costs on every edge: each restriction of a prefix is an LP and an Ipopt solve.
struct Gadgets {
  GraphOfConvexSets g;
  VertexId s = -1, t = -1;
};

Gadgets MakeGadgets(int k) {
  Gadgets out;
  GraphOfConvexSets& g = out.g;
  const double K = k + 2.0;
  auto box = [&](const std::string& name) {
    return g.AddVertex(Polytope::Box(Eigen::VectorXd::Constant(1, -K), Eigen::VectorXd::Constant(1, K)), name);
  };
  Eigen::MatrixXd diff(1, 2);
  diff << -1, 1;  // z = [x_u; x_v] -> x_v - x_u
  auto shift = [&](EdgeId e, double d) {  // x_v - x_u = d
    Eigen::MatrixXd C(1, 2);
    C << -1, 1;
    Eigen::MatrixXd A(0, 2);
    g.AddEdgeConstraint(e, Polytope(A, Eigen::VectorXd(0), C, Eigen::VectorXd::Constant(1, d)));
    g.AddEdgeCost(e, EdgeCost::SquaredNorm(diff));
  };
  out.s = g.AddVertex(Polytope::Point(Eigen::VectorXd::Zero(1)), "s");
  VertexId hub = out.s;
  for (int i = 1; i <= k; ++i) {
    const VertexId a = box("a" + std::to_string(i)), b = box("b" + std::to_string(i));
    const VertexId h = box("h" + std::to_string(i));
    shift(g.AddEdge(hub, a), -1.0);
    shift(g.AddEdge(hub, b), 1.0);
    shift(g.AddEdge(a, h), 0.0);
    shift(g.AddEdge(b, h), 0.0);
    hub = h;
  }
  out.t = g.AddVertex(Polytope::Box(Eigen::VectorXd::Constant(1, -0.5), Eigen::VectorXd::Constant(1, 0.5)), "t");
  shift(g.AddEdge(hub, out.t), 0.0);
  const VertexId c = g.AddVertex(Polytope::Point(Eigen::VectorXd::Zero(1)), "c");
  for (const EdgeId e : {g.AddEdge(out.s, c), g.AddEdge(c, out.t)}) {
    shift(e, 0.0);
    g.AddEdgeCost(e, EdgeCost::Constant(100.0));
  }
  return out;
}

double SecondsOf(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

constexpr double kLimit = 0.4;
constexpr double kTolerance = 1.5;
constexpr int kGadgets = 15;  // odd

// The paper's method alone (no path search): relaxation, rounding, then its fallbacks.
TEST(DeadlineTest, RelaxationFallbacksStopAtTheLimit) {
  const Gadgets p = MakeGadgets(kGadgets);
  SolveOptions o;
  o.max_search_checks = 0;
  o.time_limit = kLimit;
  SolveResult r;
  const double s = SecondsOf([&] { r = SolveShortestPath(p.g, p.s, p.t, o); });
  EXPECT_LE(s, kLimit + kTolerance) << r.message;
  // Either it found the detour in time (then it is the only path), or it says time ran out.
  if (r.is_success()) {
    EXPECT_NEAR(r.cost, 200.0, 1e-6);
  } else {
    EXPECT_EQ(r.status, SolveStatus::kTimeLimit) << r.message;
  }
}

// Exact mode (relaxation + rounding first, whose fallbacks run too, then Cbc) without the path
// search, and the default solve (the path search first: its interval propagation proves the
// gadget paths infeasible at once here, so this one is only a check of the result).
TEST(DeadlineTest, ExactAndDefaultStopAtTheLimit) {
  const Gadgets p = MakeGadgets(kGadgets);
  for (const bool search : {false, true}) {
    SolveOptions o;
    o.mode = search ? SolveMode::kRelaxation : SolveMode::kExact;
    o.max_search_checks = search ? 5000 : 0;
    o.time_limit = kLimit;
    SolveResult r;
    const double s = SecondsOf([&] { r = SolveShortestPath(p.g, p.s, p.t, o); });
    EXPECT_LE(s, kLimit + kTolerance) << ToString(r.status) << " " << r.message;
    if (r.is_success()) {
      EXPECT_NEAR(r.cost, 200.0, 1e-6);
      EXPECT_LE(r.lower_bound, 200.0 + 1e-6);
    } else {
      EXPECT_EQ(r.status, SolveStatus::kTimeLimit) << r.message;
    }
  }
}

// Without a limit the same problem is solved: the detour, the only path (the fallbacks work).
TEST(DeadlineTest, WithoutLimitTheDetourIsFound) {
  const Gadgets p = MakeGadgets(3);
  SolveOptions o;
  o.max_search_checks = 0;
  const SolveResult r = SolveShortestPath(p.g, p.s, p.t, o);
  ASSERT_TRUE(r.is_success()) << r.message;
  EXPECT_NEAR(r.cost, 200.0, 1e-6);
  EXPECT_LE(r.lower_bound, r.cost + 1e-9);
}

}  // namespace
}  // namespace gcs

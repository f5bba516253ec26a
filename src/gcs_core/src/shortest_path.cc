#include "gcs_core/shortest_path.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "deadline.h"
#include "lp.h"
#include "path_search.h"
#include "preprocessing.h"
#include "reach_boxes.h"
#include "perspective_program.h"
#include "restriction.h"
#include "rounding.h"

namespace gcs {

const char* ToString(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal: return "optimal";
    case SolveStatus::kFeasible: return "feasible";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kTimeLimit: return "time_limit";
    case SolveStatus::kSolverFailure: return "solver_failure";
  }
  return "unknown";
}

namespace {

using Clock = std::chrono::steady_clock;
using internal::kInf;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

using internal::Deadline;

void Log(const SolveOptions& o, const std::string& msg) {
  if (o.verbose) std::fprintf(stderr, "[gcs] %s\n", msg.c_str());
}

void Validate(const GraphOfConvexSets& g, VertexId s, VertexId t, const SolveOptions& o) {
  const int n = g.num_vertices();
  if (s < 0 || s >= n) throw std::invalid_argument("SolveShortestPath: unknown source vertex " + std::to_string(s));
  if (t < 0 || t >= n) throw std::invalid_argument("SolveShortestPath: unknown target vertex " + std::to_string(t));
  if (s == t) throw std::invalid_argument("SolveShortestPath: source and target are the same vertex");
  if (o.reach_max_boxes < 1 || o.reach_after_checks < 0)
    throw std::invalid_argument("SolveShortestPath: reach_max_boxes must be >= 1 and reach_after_checks >= 0");
  if (o.max_rounded_paths < 1 || o.max_rounding_trials < 1)
    throw std::invalid_argument("SolveShortestPath: max_rounded_paths and max_rounding_trials must be >= 1");
  if (!(o.flow_tolerance >= 0.0 && o.flow_tolerance < 1.0))
    throw std::invalid_argument("SolveShortestPath: flow_tolerance must be in [0, 1)");
  if (!(o.time_limit > 0.0)) throw std::invalid_argument("SolveShortestPath: time_limit must be > 0");
  if (!(o.optimality_gap >= 0.0)) throw std::invalid_argument("SolveShortestPath: optimality_gap must be >= 0");
}

bool TargetReachable(const GraphOfConvexSets& g, VertexId s, VertexId t,
                     const std::vector<bool>& active) {
  std::vector<bool> seen(g.num_vertices(), false);
  std::deque<VertexId> q{s};
  seen[s] = true;
  while (!q.empty()) {
    const VertexId v = q.front();
    q.pop_front();
    if (v == t) return true;
    for (EdgeId e : g.vertex(v).out)
      if (active[e] && !seen[g.edge(e).v]) {
        seen[g.edge(e).v] = true;
        q.push_back(g.edge(e).v);
      }
  }
  return false;
}

bool IntegralCosts(const GraphOfConvexSets& g, const std::vector<bool>& active) {
  for (EdgeId e = 0; e < g.num_edges(); ++e) {
    if (!active[e]) continue;
    for (const auto& c : g.edge(e).costs)
      if (c.kind != EdgeCost::Kind::kConstant || c.c != std::floor(c.c)) return false;
  }
  return true;
}

bool HasNonconvex(const GraphOfConvexSets& g, const std::vector<EdgeId>& path) {
  for (EdgeId e : path)
    if (!g.edge(e).nonconvex.empty()) return true;
  return false;
}

internal::ProgramOptions ProgramOptionsOf(const SolveOptions& o, bool binary, const Deadline& dl) {
  internal::ProgramOptions po;
  po.deadline = dl;
  po.binary = binary;
  po.two_cycle_cuts = o.two_cycle_cuts;
  po.spatial_two_cycle_cuts = o.spatial_two_cycle_cuts && !binary;
  po.drop_redundant_rows = o.drop_redundant_rows;
  po.lazy_two_cycle_cuts = o.lazy_two_cycle_cuts && !binary;
  return po;
}

void FillPath(const GraphOfConvexSets& g, const std::vector<EdgeId>& edges,
              const internal::RestrictionOutcome& r, SolveResult* out) {
  out->path_edges = edges;
  out->path = internal::PathVertices(g, edges);
  out->points = r.points;
  out->cost = r.cost;
}

// With integral path costs (SolveOptions::integral_cost_bound) a bound rounds up to the next
// integer.
double IntegralBound(double lower_bound, bool integral) {
  return integral && std::isfinite(lower_bound) ? std::ceil(lower_bound - 1e-6) : lower_bound;
}

void Finish(const SolveOptions& o, bool integral, SolveResult* r) {
  r->lower_bound = IntegralBound(r->lower_bound, integral);
  if (r->is_success()) {
    r->lower_bound = std::min(r->lower_bound, r->cost);
    r->gap = (r->cost - r->lower_bound) / std::max(std::abs(r->cost), 1e-9);
    if (r->gap < 0) r->gap = 0;
    r->status = r->gap <= o.optimality_gap ? SolveStatus::kOptimal : SolveStatus::kFeasible;
  }
}

// The convex relaxation with tangent cuts. Returns the LP solution (x over the program's columns).
internal::LpSolution SolveRelaxation(const GraphOfConvexSets& g, internal::PerspectiveProgram& p,
                                     const SolveOptions& o, const Deadline& dl, SolveStats* stats) {
  internal::LpSolver solver;
  solver.SetVerbose(o.verbose);
  solver.SetBarrier(true);
  // Norm costs need rounds of tangent cuts: each re-solve is a dual simplex warm-started from
  // the last basis, which only a crossover provides (a barrier from scratch per round is slower).
  solver.SetCrossover(o.relaxation_crossover || !p.norm_terms.empty());
  solver.Load(p.lp);
  // First cuts: each norm term at a point of its edge's sets, so the first LP already prices
  // the norm costs.
  if (!p.norm_terms.empty()) {
    std::vector<std::optional<Eigen::VectorXd>> centre(g.num_vertices());
    auto point_of = [&](VertexId v) -> const std::optional<Eigen::VectorXd>& {
      if (!centre[v]) centre[v] = g.vertex(v).set.FeasiblePoint().value_or(Eigen::VectorXd::Zero(g.vertex(v).set.dim()));
      return centre[v];
    };
    std::vector<internal::SparseRow> first;
    for (int k = 0; k < static_cast<int>(p.norm_terms.size()); ++k) {
      const Edge& ed = g.edge(p.norm_terms[k].edge);
      Eigen::VectorXd z0(g.edge_dim(p.norm_terms[k].edge));
      z0 << *point_of(ed.u), *point_of(ed.v);
      first.push_back(internal::TangentCut(g, p, k, z0));
    }
    stats->cuts += static_cast<int>(first.size());
    solver.AddRows(first);
  }
  internal::LpSolution sol = solver.Solve(dl.remaining());
  // Re-solve with the lazy two-cycle cuts the solution violates and with tangent cuts for the
  // norm terms below their true value, until neither is left (the lazy rows are finitely many)
  // or the norm cuts are within tolerance. Every LP on the way is a relaxation of the full one,
  // so any of their values is a valid bound.
  for (int norm_rounds = 0; sol.status == internal::LpStatus::kOptimal && !dl.expired();) {
    std::vector<internal::SparseRow> rows = internal::TakeViolatedLazyRows(&p, sol.x, 1e-7);
    stats->lazy_cuts += static_cast<int>(rows.size());
    if (norm_rounds < o.max_cut_rounds) {
      double shortfall = 0;
      auto cuts = internal::ViolatedCuts(g, p, sol.x, 1e-9, &shortfall);
      if (!cuts.empty() && shortfall > o.cut_tolerance * std::max(1.0, std::abs(sol.objective))) {
        ++norm_rounds;
        ++stats->cut_rounds;
        stats->cuts += static_cast<int>(cuts.size());
        rows.insert(rows.end(), cuts.begin(), cuts.end());
      }
    }
    if (rows.empty()) break;
    solver.AddRows(rows);
    internal::LpSolution next = solver.Solve(dl.remaining());
    // Cuts cannot make the LP infeasible (the epigraph variables are unbounded above, the
    // two-cycle cuts hold at every path): a failed re-solve is numerical; the last optimal value
    // is still a valid bound.
    if (next.status != internal::LpStatus::kOptimal) break;
    sol = std::move(next);
  }
  return sol;
}

// A full column assignment of the program for a path with its points (for Cbc's incumbent).
std::vector<double> ProgramPoint(const GraphOfConvexSets& g, const internal::PerspectiveProgram& p,
                                 const SolveResult& r) {
  std::vector<double> x(p.lp.num_cols(), 0.0);
  for (size_t i = 0; i < r.path_edges.size(); ++i) {
    const EdgeId e = r.path_edges[i];
    x[p.phi[e]] = 1.0;
    for (int j = 0; j < r.points[i].size(); ++j) x[p.y0[e] + j] = r.points[i](j);
    for (int j = 0; j < r.points[i + 1].size(); ++j) x[p.z0[e] + j] = r.points[i + 1](j);
  }
  for (VertexId w = 0; w < static_cast<VertexId>(p.through.size()); ++w) {
    if (p.through[w] < 0) continue;
    for (EdgeId e : g.vertex(w).out)
      if (p.phi[e] >= 0) x[p.through[w]] += x[p.phi[e]];
  }
  for (const auto& term : p.norm_terms) {
    if (x[p.phi[term.edge]] < 0.5) continue;
    const Eigen::VectorXd w = internal::EdgeVariable(g, p, term.edge, x);
    x[term.ell] = g.edge(term.edge).costs[term.cost].Evaluate(w);
  }
  return x;
}

void AddRowsToProgram(const std::vector<internal::SparseRow>& rows, internal::LinearProgram* lp) {
  for (const auto& r : rows) {
    const int row = lp->AddRow(r.lo, r.hi);
    for (size_t k = 0; k < r.cols.size(); ++k) lp->Add(row, r.cols[k], r.vals[k]);
  }
}

// Best restriction over candidate paths; returns false if none is feasible. With non-convex
// constraints, the candidates are tried in increasing convex cost (a lower bound of their
// non-convex cost) until no remaining one can beat the best non-convex solution.
// Without them, the candidates are tried in increasing order of their combinatorial lower bound
// (sum of EdgeCostLowerBound): once that reaches the best cost found, or the best cost reaches
// `bound` (a lower bound of every path, e.g. the relaxation's), no remaining candidate can be
// better, so the result is the best of all candidates without solving every restriction.
bool BestRestriction(const GraphOfConvexSets& g, const std::vector<std::vector<EdgeId>>& paths,
                     const SolveOptions& o, const Deadline& dl, SolveResult* r,
                     double bound = -kInf) {
  struct Candidate {
    const std::vector<EdgeId>* path;
    internal::RestrictionOutcome convex;
  };
  bool any_nonconvex = false;
  std::vector<double> lb(paths.size(), 0.0);
  for (size_t k = 0; k < paths.size(); ++k) {
    any_nonconvex = any_nonconvex || HasNonconvex(g, paths[k]);
    for (EdgeId e : paths[k]) lb[k] += internal::EdgeCostLowerBound(g, e);
  }
  std::vector<size_t> order(paths.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  if (!any_nonconvex)
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return lb[a] < lb[b]; });
  std::vector<Candidate> feasible;
  double best = kInf;
  for (size_t k : order) {
    if (dl.expired()) break;  // no restriction is started past the deadline
    if (!any_nonconvex && (lb[k] >= best - 1e-12 || best <= bound + 1e-9)) break;
    auto out = internal::SolvePathRestriction(g, paths[k], o, false, dl.remaining());
    ++r->stats.restrictions_solved;
    if (out.status != internal::RestrictionOutcome::Status::kSolved) continue;
    best = std::min(best, out.cost);
    feasible.push_back({&paths[k], std::move(out)});
  }
  r->stats.paths_feasible = static_cast<int>(feasible.size());
  if (feasible.empty()) return false;
  std::stable_sort(feasible.begin(), feasible.end(),
                   [](const Candidate& a, const Candidate& b) { return a.convex.cost < b.convex.cost; });
  bool found = false;
  for (const auto& c : feasible) {
    if (found && c.convex.cost >= r->cost - 1e-12) break;
    if (!HasNonconvex(g, *c.path)) {
      FillPath(g, *c.path, c.convex, r);
      found = true;
      continue;
    }
    if (dl.expired()) break;
    const auto out = internal::SolvePathRestriction(g, *c.path, o, true, dl.remaining());
    if (out.status == internal::RestrictionOutcome::Status::kSolved && out.nonconvex_satisfied &&
        (!found || out.cost < r->cost - 1e-12)) {
      FillPath(g, *c.path, out, r);
      found = true;
    }
  }
  if (!found) r->message += "the non-convex constraints could not be met on any candidate path; ";
  return found;
}

SolveResult Exact(const GraphOfConvexSets& g, VertexId s, VertexId t, const std::vector<bool>& active,
                  const SolveOptions& o, const Deadline& dl, SolveResult seed, bool integral);

// Relaxation, rounding, restriction. If no candidate is feasible and `fallback_to_exact`, the
// exact program decides; otherwise the result is a kSolverFailure without a path.
SolveResult Relaxation(const GraphOfConvexSets& g, VertexId s, VertexId t,
                       const std::vector<bool>& active, const SolveOptions& o, const Deadline& dl,
                       bool integral, bool fallback_to_exact,
                       std::vector<double>* phi_reduced_costs = nullptr,
                       double* reduced_cost_base = nullptr) {
  SolveResult r;
  if (dl.expired()) {
    r.status = SolveStatus::kTimeLimit;
    r.message = "time limit reached before the convex relaxation";
    return r;
  }
  auto t0 = Clock::now();
  auto p = internal::BuildPerspectiveProgram(g, s, t, active, ProgramOptionsOf(o, false, dl),
                                                   &r.stats.redundant_rows);
  auto t1 = Clock::now();
  r.stats.build_ms = Ms(t0, t1);
  r.stats.lp_rows = p.lp.num_rows();
  r.stats.lp_cols = p.lp.num_cols();
  Log(o, "relaxation: " + std::to_string(p.lp.num_rows()) + " rows, " +
             std::to_string(p.lp.num_cols()) + " columns");
  const auto sol = SolveRelaxation(g, p, o, dl, &r.stats);
  auto t2 = Clock::now();
  r.stats.relaxation_ms = Ms(t1, t2);
  if (sol.status == internal::LpStatus::kInfeasible) {
    r.status = SolveStatus::kInfeasible;
    r.message = "the convex relaxation is infeasible: no path satisfies the constraints";
    return r;
  }
  if (sol.status == internal::LpStatus::kTimeLimit) {
    r.status = SolveStatus::kTimeLimit;
    r.message = "time limit reached in the convex relaxation";
    return r;
  }
  if (sol.status != internal::LpStatus::kOptimal) {
    r.status = SolveStatus::kSolverFailure;
    r.message = "the LP solver failed on the convex relaxation";
    return r;
  }
  r.relaxation_cost = sol.objective;
  // The weak-duality bound of the duals, never above the primal value: exact at a vertex, and
  // the certificate at the barrier's interior point, whose objective is a primal value.
  r.lower_bound = std::isfinite(sol.dual_bound) ? std::min(sol.objective, sol.dual_bound) : sol.objective;
  if (o.verbose) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "relaxation primal %.12g, dual bound %.12g", sol.objective, sol.dual_bound);
    Log(o, buf);
  }
  if (phi_reduced_costs != nullptr && sol.reduced_costs.size() == sol.x.size()) {
    // Reduced costs of the flows: a path through edge e has relaxation value at least
    // L + rc_e, L the Lagrangian bound of the same duals (weak duality with phi_e fixed at 1;
    // up to the dual infeasibility).
    phi_reduced_costs->assign(g.num_edges(), -kInf);
    if (reduced_cost_base != nullptr) *reduced_cost_base = r.lower_bound;
    for (EdgeId e = 0; e < g.num_edges(); ++e)
      if (p.phi[e] >= 0) (*phi_reduced_costs)[e] = sol.reduced_costs[p.phi[e]] - 10.0 * sol.dual_infeasibility;
  }
  r.flows.assign(g.num_edges(), 0.0);
  for (EdgeId e = 0; e < g.num_edges(); ++e)
    if (p.phi[e] >= 0) r.flows[e] = std::clamp(sol.x[p.phi[e]], 0.0, 1.0);
  Log(o, "relaxation cost " + std::to_string(sol.objective) + " in " + std::to_string(r.stats.relaxation_ms) + " ms");

  auto rounding = internal::SamplePaths(g, s, t, r.flows, o.flow_tolerance, o.max_rounded_paths,
                                        o.max_rounding_trials, o.rounding_seed);
  const auto greedy = internal::GreedyPath(g, s, t, r.flows, o.flow_tolerance);
  if (!greedy.empty() && std::find(rounding.paths.begin(), rounding.paths.end(), greedy) == rounding.paths.end())
    rounding.paths.insert(rounding.paths.begin(), greedy);
  auto t3 = Clock::now();
  r.stats.rounding_ms = Ms(t2, t3);
  r.stats.paths_tried = rounding.trials;
  r.stats.paths_distinct = static_cast<int>(rounding.paths.size());
  Log(o, "rounding: " + std::to_string(rounding.paths.size()) + " distinct paths, " +
             std::to_string(rounding.duplicates) + " duplicates in " + std::to_string(rounding.trials) + " trials");
  const bool ok = BestRestriction(g, rounding.paths, o, dl, &r, IntegralBound(r.lower_bound, integral));
  r.stats.restriction_ms = Ms(t3, Clock::now());
  if (ok) {
    r.status = SolveStatus::kFeasible;
    Finish(o, integral, &r);
    return r;
  }
  // Out of time without a path: no fallback starts (each is a search of many restrictions, or
  // the exact program). The relaxation's bound stays.
  auto out_of_time = [&](const char* where) {
    r.status = SolveStatus::kTimeLimit;
    r.message += std::string("time limit reached ") + where + " without a feasible path; ";
    return r;
  };
  if (dl.expired()) return out_of_time("in the rounding");
  if (r.stats.paths_feasible > 0) {
    // Convex candidates exist, the non-convex constraints failed on all of them: the exact
    // (convex) program would only find such a path again.
    r.status = SolveStatus::kSolverFailure;
    return r;
  }
  // Second chance: follow the flow depth-first, backtracking at every prefix whose convex
  // restriction is infeasible.
  {
    const auto t4 = Clock::now();
    int checks = 0;
    // Past the deadline every prefix is rejected without an LP: the search unwinds at once.
    auto prefix_ok = [&](const std::vector<EdgeId>& prefix) {
      return !dl.expired() &&
             internal::SolvePathRestriction(g, prefix, o, false, dl.remaining()).status ==
                 internal::RestrictionOutcome::Status::kSolved;
    };
    auto guided = internal::FeasibilityGuidedPath(g, s, t, r.flows, o.flow_tolerance,
                                                  o.max_guided_checks, prefix_ok, &checks);
    if (guided.empty() && !dl.expired()) {
      // The flow's support holds no feasible path: search every edge, flow-carrying ones first.
      // Ties broken towards the target: fewer edges from the head to t first.
      std::vector<int> hops(g.num_vertices(), g.num_vertices());
      std::deque<VertexId> q{t};
      hops[t] = 0;
      while (!q.empty()) {
        const VertexId v = q.front();
        q.pop_front();
        for (EdgeId e : g.vertex(v).in)
          if (active[e] && hops[g.edge(e).u] > hops[v] + 1) {
            hops[g.edge(e).u] = hops[v] + 1;
            q.push_back(g.edge(e).u);
          }
      }
      std::vector<double> all = r.flows;
      for (EdgeId e = 0; e < g.num_edges(); ++e)
        if (active[e]) all[e] += 1e-9 / (1.0 + hops[g.edge(e).v]);
      int more = 0;
      guided = internal::FeasibilityGuidedPath(g, s, t, all, 0.0, o.max_guided_checks, prefix_ok, &more);
      checks += more;
    }
    r.stats.restriction_ms += Ms(t4, Clock::now());
    Log(o, "feasibility-guided search: " + std::to_string(checks) + " prefix checks, " +
               (guided.empty() ? "no path" : "found a path"));
    if (!guided.empty() && BestRestriction(g, {guided}, o, dl, &r)) {
      r.stats.paths_distinct += 1;
      r.status = SolveStatus::kFeasible;
      Finish(o, integral, &r);
      return r;
    }
    if (dl.expired()) return out_of_time("in the feasibility-guided search");
  }
  r.message += "rounding found no feasible path; ";
  if (!fallback_to_exact) {
    r.status = SolveStatus::kSolverFailure;
    return r;
  }
  // Fall back to the exact program: rounding failing does not prove infeasibility.
  Log(o, "rounding found no feasible path: falling back to the exact program");
  return Exact(g, s, t, active, o, dl, r, integral);
}

SolveResult Exact(const GraphOfConvexSets& g, VertexId s, VertexId t, const std::vector<bool>& active,
                  const SolveOptions& o, const Deadline& dl, SolveResult seed, bool integral) {
  SolveResult r = std::move(seed);
  if (dl.expired()) {  // not even the program is built
    if (r.is_success()) {
      Finish(o, integral, &r);
      r.message += "time limit reached before the exact program; ";
    } else {
      r.status = SolveStatus::kTimeLimit;
      r.message += "time limit reached before the exact program without a path; ";
    }
    return r;
  }
  auto t0 = Clock::now();
  auto p = internal::BuildPerspectiveProgram(g, s, t, active, ProgramOptionsOf(o, true, dl),
                                             &r.stats.redundant_rows);
  r.stats.build_ms += Ms(t0, Clock::now());
  r.stats.lp_rows = p.lp.num_rows();
  r.stats.lp_cols = p.lp.num_cols();
  double bound = r.lower_bound;
  std::vector<internal::SparseRow> cuts;
  // Norm costs: tangent cuts at the incumbent's points make the first MILP's costs exact there.
  if (r.is_success()) {
    const auto x = ProgramPoint(g, p, r);
    for (int k = 0; k < static_cast<int>(p.norm_terms.size()); ++k)
      if (x[p.phi[p.norm_terms[k].edge]] > 0.5)
        cuts.push_back(internal::TangentCut(g, p, k, internal::EdgeVariable(g, p, p.norm_terms[k].edge, x)));
  }
  for (int round = 0; round < std::max(1, o.max_cut_rounds); ++round) {
    if (dl.expired()) break;  // the program's build may have taken the rest
    internal::LinearProgram lp = p.lp;
    AddRowsToProgram(cuts, &lp);
    std::vector<double> incumbent;
    if (r.is_success()) incumbent = ProgramPoint(g, p, r);
    auto t1 = Clock::now();
    const auto mip = internal::SolveMilp(lp, dl.remaining(), o.optimality_gap,
                                         r.is_success() ? &incumbent : nullptr, o.verbose);
    r.stats.relaxation_ms += Ms(t1, Clock::now());
    r.stats.mip_nodes += mip.nodes;
    if (mip.status == internal::LpStatus::kInfeasible) {
      if (!r.is_success()) {
        r.status = SolveStatus::kInfeasible;
        r.message += "the mixed-integer program is infeasible: no path exists";
        return r;
      }
      bound = std::max(bound, r.cost);  // nothing better than the incumbent exists
      break;
    }
    if (std::isfinite(mip.best_bound)) bound = std::max(bound, mip.best_bound);
    if (!mip.has_solution) {
      if (!r.is_success()) {
        r.status = mip.status == internal::LpStatus::kTimeLimit ? SolveStatus::kTimeLimit
                                                                 : SolveStatus::kSolverFailure;
        r.message += mip.status == internal::LpStatus::kTimeLimit ? "time limit without a path"
                                                                   : "the MIP solver failed";
        r.lower_bound = bound;
        return r;
      }
      break;
    }
    // The MILP's path, re-solved by its restriction for clean points and the exact cost.
    std::vector<double> flows(g.num_edges(), 0.0);
    for (EdgeId e = 0; e < g.num_edges(); ++e)
      if (p.phi[e] >= 0) flows[e] = mip.x[p.phi[e]];
    const auto path = internal::GreedyPath(g, s, t, flows, 0.5);
    if (!path.empty()) {
      const auto out = internal::SolvePathRestriction(g, path, o, false, dl.remaining());
      if (out.status == internal::RestrictionOutcome::Status::kSolved &&
          (!r.is_success() || out.cost < r.cost - 1e-12)) {
        FillPath(g, path, out, &r);
        r.status = SolveStatus::kFeasible;
        r.flows = flows;
      }
      if (out.status == internal::RestrictionOutcome::Status::kSolved) {
        SolveResult tmp;
        tmp.path_edges = path;
        tmp.points = out.points;
        const auto x = ProgramPoint(g, p, tmp);
        for (int k = 0; k < static_cast<int>(p.norm_terms.size()); ++k)
          if (x[p.phi[p.norm_terms[k].edge]] > 0.5)
            cuts.push_back(internal::TangentCut(g, p, k, internal::EdgeVariable(g, p, p.norm_terms[k].edge, x)));
      }
    }
    if (p.norm_terms.empty() || mip.status == internal::LpStatus::kTimeLimit || dl.expired()) break;
    if (r.is_success() && bound >= internal::Cutoff(r.cost, o)) break;
    double shortfall = 0;
    auto more = internal::ViolatedCuts(g, p, mip.x, o.cut_tolerance, &shortfall);
    if (more.empty()) break;
    ++r.stats.cut_rounds;
    r.stats.cuts += static_cast<int>(more.size());
    cuts.insert(cuts.end(), more.begin(), more.end());
  }
  if (!r.is_success()) {
    r.status = dl.expired() ? SolveStatus::kTimeLimit : SolveStatus::kSolverFailure;
    r.message += "no feasible path found by the exact program";
    return r;
  }
  if (HasNonconvex(g, r.path_edges)) {
    const auto out = internal::SolvePathRestriction(g, r.path_edges, o, true, dl.remaining());
    if (out.status == internal::RestrictionOutcome::Status::kSolved && out.nonconvex_satisfied)
      FillPath(g, r.path_edges, out, &r);
    else
      r.message += "the non-convex constraints could not be met on the optimal convex path; ";
  }
  r.lower_bound = bound;
  Finish(o, integral, &r);
  if (dl.expired() && r.status == SolveStatus::kFeasible) r.message += "time limit reached; ";
  return r;
}

}  // namespace

namespace {

// A warm start fits if it was made for this source and target at a revision the graph has passed,
// with a path (if any) of existing edges from s to t and one point per vertex of it.
bool WarmStartFits(const GraphOfConvexSets& g, VertexId s, VertexId t, const WarmStart& w) {
  if (w.source != s || w.target != t || w.revision > g.revision()) return false;
  if (std::isnan(w.lower_bound)) return false;
  for (EdgeId e : w.path_edges)
    if (e < 0 || e >= g.num_edges()) return false;
  return w.path_edges.empty() || w.points.size() == w.path_edges.size() + 1;
}

// The warm start in the search's terms: which edges changed since (added or given a constraint or
// cost after its revision), their distances, and its path as an incumbent if every edge of it is
// still there unchanged (then its sets and constraints are too: vertex sets never change).
internal::WarmSearch MakeWarmSearch(const GraphOfConvexSets& g, const std::vector<bool>& active,
                                    const std::vector<double>& cost_lb, const std::vector<double>& h,
                                    const WarmStart& w) {
  internal::WarmSearch ws;
  ws.old_bound = w.lower_bound;
  ws.changed.assign(g.num_edges(), false);
  for (EdgeId e = 0; e < g.num_edges(); ++e) {
    if (!g.edge(e).removed && g.edge(e).revision > w.revision) {
      ws.changed[e] = true;
      ++ws.num_changed;
    }
  }
  ws.h_changed = internal::ChangedDistances(g, active, ws.changed, cost_lb, h);
  bool intact = !w.path_edges.empty() && std::isfinite(w.cost);
  for (EdgeId e : w.path_edges)
    intact = intact && active[e] && !ws.changed[e];
  if (intact) {
    const std::vector<VertexId> vs = internal::PathVertices(g, w.path_edges);
    for (size_t i = 0; i < vs.size() && intact; ++i)
      intact = w.points[i].size() == g.vertex(vs[i]).set.dim();
  }
  if (intact) {
    ws.has_incumbent = true;
    ws.path = w.path_edges;
    ws.restriction.status = internal::RestrictionOutcome::Status::kSolved;
    ws.restriction.points = w.points;
    ws.restriction.cost = w.cost;
    ws.restriction.nonconvex_satisfied = true;
  }
  return ws;
}

// Prefix checks of a round of the search with reachability boxes before the next round doubles
// the boxes per vertex.
constexpr int kEscalationChecks = 500;

/// What the phases of SolveShortestPath share.
struct SolveContext {
  const GraphOfConvexSets& g;
  VertexId s, t;
  const SolveOptions& o;
  const Deadline& dl;
  std::vector<bool> active;    ///< usable edges (none into s or out of t, preprocessing applied)
  bool integral = false;       ///< every active edge cost is an integer constant
  bool bounded = false;        ///< every active edge has a finite point-independent cost bound
  std::vector<double> cost_lb{};  ///< point-independent lower bound of every edge's cost
  std::vector<double> h{}, from_s{};  ///< lower bounds of the cost to t / from s (when bounded)
  SolveStats search_stats{};   ///< the search's and tightening's statistics

  /// The least cost of any s-t path through edge e.
  double Through(EdgeId e) const {
    return from_s[g.edge(e).u] + std::max(0.0, cost_lb[e]) + h[g.edge(e).v];
  }
};

/// Rounds of reachability boxes and search after the plain search `so` did not settle:
/// reach_max_boxes boxes per vertex, then twice and four times as many if the search has not
/// settled within kEscalationChecks checks (the union keeps more of the "or" between the edges
/// out of a vertex). The last round gets the rest of the budget. Raises c.h to the boxes'
/// bounds.
internal::SearchOutcome SearchWithReachBoxes(SolveContext& c, double unit, const internal::WarmSearch* ws,
                                             internal::SearchOutcome so) {
  const SolveOptions& o = c.o;
  for (int boxes = o.reach_max_boxes;; boxes *= 2) {
    const bool last = boxes >= 4 * o.reach_max_boxes;
    const auto tr = Clock::now();
    // Levels past the optimum change no key (a prefix whose bound passes the last level is
    // keyed max_level + 1, above the cutoff if the optimum is at most that): the first round
    // goes 3 levels past h(s), the later ones to twice h(s) and then some.
    const double hs = std::ceil(c.h[c.s] / unit - 1e-9);
    const int max_level =
        static_cast<int>(std::min(1000.0, boxes == o.reach_max_boxes ? hs + 3 : 2.0 * hs + 8));
    const internal::ReachBoxes reach(c.g, c.t, c.active, c.cost_lb, unit, max_level, boxes, c.dl);
    // Every vertex's distance is at least its set's reachability bound.
    for (VertexId v = 0; v < c.g.num_vertices(); ++v) c.h[v] = std::max(c.h[v], reach.VertexBound(v));
    c.search_stats.reach_ms += Ms(tr, Clock::now());
    c.search_stats.reach_levels = reach.levels();
    c.search_stats.reach_boxes = boxes;
    Log(o, "reachability boxes (" + std::to_string(boxes) + " per vertex): " +
               std::to_string(reach.levels()) + " levels, " + std::to_string(reach.propagations()) +
               " propagations, h(s) " + std::to_string(c.h[c.s]) + ", " +
               std::to_string(Ms(tr, Clock::now())) + " ms (the search has not settled in " +
               std::to_string(so.checks) + " checks)");
    const int checks_before = so.checks;
    const int left = o.max_search_checks - checks_before;
    const int budget = last ? std::max(1, left) : std::max(1, std::min(left, kEscalationChecks));
    internal::SearchOutcome next = internal::SearchPaths(c.g, c.s, c.t, c.active, c.cost_lb, c.h, o,
                                                         budget, c.dl.remaining(), &reach, ws);
    // Both bounds are valid; the better path wins (a search settles relative to its own path,
    // which is at least as good unless it found none).
    next.lower_bound = std::max(next.lower_bound, so.lower_bound);
    if (!next.found && so.found) {
      next.found = true;
      next.path = so.path;
      next.restriction = so.restriction;
      next.settled = next.settled && next.lower_bound >= internal::Cutoff(so.restriction.cost, o);
    } else if (next.found && so.found && so.restriction.cost < next.restriction.cost) {
      next.path = so.path;
      next.restriction = so.restriction;
      next.settled = next.lower_bound >= internal::Cutoff(so.restriction.cost, o);
    }
    next.checks += checks_before;
    next.expanded += so.expanded;
    so = std::move(next);
    if (so.settled || last || so.checks >= o.max_search_checks || c.dl.expired()) return so;
  }
}

/// 1. The path search (c.bounded only): certifies alone, or gives a path and a bound; then the
/// edges through which no path can beat that path are dropped from *rest.
internal::SearchOutcome PathSearch(SolveContext& c, std::vector<bool>* rest) {
  const SolveOptions& o = c.o;
  const GraphOfConvexSets& g = c.g;
  internal::SearchOutcome so;
  const auto t0 = Clock::now();
  c.h = internal::BoundDistances(g, c.t, c.active, c.cost_lb, /*forward=*/false);
  c.from_s = internal::BoundDistances(g, c.s, c.active, c.cost_lb, /*forward=*/true);
  std::optional<internal::WarmSearch> warm;
  if (o.warm_start && WarmStartFits(g, c.s, c.t, *o.warm_start)) {
    warm.emplace(MakeWarmSearch(g, c.active, c.cost_lb, c.h, *o.warm_start));
    c.search_stats.warm_start_used = warm->has_incumbent ? 2 : 1;
    c.search_stats.changed_edges = warm->num_changed;
    Log(o, "warm start: " + std::to_string(warm->num_changed) + " edges added or changed, earlier bound " +
               std::to_string(warm->old_bound) + (warm->has_incumbent ? ", earlier path kept" : ", earlier path gone"));
  }
  const internal::WarmSearch* ws = warm ? &*warm : nullptr;
  // First the plain search with a small budget: on fields whose sets chain easily it settles
  // at once. Only if it does not are the reachability boxes built (they cost more than such a
  // whole solve) and the search run again with them.
  const int probe =
      o.reach_heuristic ? std::min(o.max_search_checks, o.reach_after_checks) : o.max_search_checks;
  if (probe > 0) {
    so = internal::SearchPaths(g, c.s, c.t, c.active, c.cost_lb, c.h, o, probe, c.dl.remaining(), nullptr, ws);
  }
  double unit = kInf;  // a level: the smallest positive edge cost lower bound
  for (EdgeId e = 0; e < g.num_edges(); ++e)
    if (c.active[e] && c.cost_lb[e] > 1e-9) unit = std::min(unit, c.cost_lb[e]);
  if (!so.settled && o.reach_heuristic && std::isfinite(c.h[c.s]) && std::isfinite(unit) &&
      !c.dl.expired()) {
    so = SearchWithReachBoxes(c, unit, ws, std::move(so));
  } else if (!so.settled && probe < o.max_search_checks && !c.dl.expired()) {
    // No boxes (no positive cost unit, or turned off): the plain search with its whole budget.
    const int probe_checks = so.checks;
    so = internal::SearchPaths(g, c.s, c.t, c.active, c.cost_lb, c.h, o, o.max_search_checks,
                               c.dl.remaining(), nullptr, ws);
    so.checks += probe_checks;
  }
  c.search_stats.search_checks = so.checks;
  c.search_stats.search_expanded = so.expanded;
  if (so.found && !so.settled) {
    // Edges on which every path costs at least the cutoff cannot lead to a better path.
    const double cutoff = internal::Cutoff(so.restriction.cost, o);
    for (EdgeId e = 0; e < g.num_edges(); ++e) {
      if (!(*rest)[e]) continue;
      if (!(c.Through(e) < cutoff)) {
        (*rest)[e] = false;
        ++c.search_stats.edges_pruned;
      }
    }
  }
  c.search_stats.search_ms = Ms(t0, Clock::now());
  Log(o, "path search: " + std::to_string(so.checks) + " prefix checks (" + std::to_string(so.extended) +
             " by extension, " + std::to_string(so.bounded) + " by bounds), " +
             (so.found ? "cost " + std::to_string(so.restriction.cost) : std::string("no path")) +
             ", bound " + std::to_string(so.lower_bound) + (so.settled ? " (settled)" : "") + ", " +
             std::to_string(c.search_stats.edges_pruned) + " edges pruned");
  return so;
}

/// The result of a settled search: its path certified, or no path.
void SettledResult(const SolveContext& c, const internal::SearchOutcome& so, SolveResult* r) {
  if (so.found) {
    FillPath(c.g, so.path, so.restriction, r);
    r->status = SolveStatus::kFeasible;
    r->lower_bound = so.lower_bound;
    r->message = "certified by the path search; ";
    Finish(c.o, c.integral, r);
  } else {
    r->status = SolveStatus::kInfeasible;
    r->lower_bound = kInf;
    r->message = "the path search proved that no path satisfies the convex constraints";
  }
}

/// 2. Relaxation + rounding (exact: then branch and bound) on the pruned graph `rest`, combined
/// with the search's path and bound. Leaves the last relaxation's reduced costs in *rc.
void RelaxAndRound(const SolveContext& c, const internal::SearchOutcome& so, const std::vector<bool>& rest,
                   SolveResult* r, std::vector<double>* rc, double* rc_value) {
  const GraphOfConvexSets& g = c.g;
  const SolveOptions& o = c.o;
  const bool have = so.found;
  SolveResult rr;
  if (have && !TargetReachable(g, c.s, c.t, rest)) {
    rr.status = SolveStatus::kInfeasible;  // no better path than the search's can exist
    rr.lower_bound = kInf;
  } else if (o.mode == SolveMode::kRelaxation) {
    rr = Relaxation(g, c.s, c.t, rest, o, c.dl, c.integral, /*fallback_to_exact=*/!have, rc, rc_value);
  } else if (!o.exact_warm_start) {
    rr = Exact(g, c.s, c.t, rest, o, c.dl, SolveResult{}, c.integral);
  } else {
    // Relaxation + rounding first: its path seeds the branch and bound, its value bounds it.
    rr = Relaxation(g, c.s, c.t, rest, o, c.dl, c.integral, /*fallback_to_exact=*/false);
    const bool settled = rr.status == SolveStatus::kOptimal || rr.status == SolveStatus::kInfeasible;
    if (!settled && !c.dl.expired()) rr = Exact(g, c.s, c.t, rest, o, c.dl, rr, c.integral);
  }
  *r = std::move(rr);
  if (!have) {
    r->lower_bound = std::max(r->lower_bound, so.lower_bound);
    if (r->is_success()) Finish(o, c.integral, r);
    return;
  }
  // Combine: the pruned graph's bound covers only paths better than the search's path.
  const double best = so.restriction.cost;
  const double rest_lb = r->status == SolveStatus::kInfeasible ? kInf : r->lower_bound;
  const double lb = std::max(so.lower_bound, std::min(best, rest_lb));
  if (!r->is_success() || r->cost >= best) {
    const std::string msg = r->message;
    FillPath(g, so.path, so.restriction, r);
    r->message = msg;
  }
  r->status = SolveStatus::kFeasible;
  r->lower_bound = lb;
  Finish(o, c.integral, r);
}

/// 3. Tighten: with a path of cost C known, drop every edge through which no path can beat C
/// (combinatorial bounds and reduced-cost fixing); the relaxation of what is left bounds every
/// better path, and is tighter than the first (fewer edges to split the flow over). Repeats
/// while it pays (at most 3 rounds).
void Tighten(SolveContext& c, std::vector<bool> current, std::vector<double> rc, double rc_value,
             SolveResult* r) {
  const GraphOfConvexSets& g = c.g;
  const SolveOptions& o = c.o;
  for (int round = 0; c.bounded && round < 3 && r->status == SolveStatus::kFeasible && !c.dl.expired();
       ++round) {
    const double best = r->cost;
    const double cutoff = internal::Cutoff(best, o);
    // Keep an edge only if a path through it may cost <= keep (integral costs: C - 1).
    const double keep = c.integral ? best - 1.0 : cutoff;
    const bool use_rc = rc.size() == static_cast<size_t>(g.num_edges()) && std::isfinite(rc_value);
    const double margin = 1e-6 * (1.0 + std::abs(rc_value));
    std::vector<bool> tight = current;
    int before = 0, kept = 0;
    for (EdgeId e = 0; e < g.num_edges(); ++e) {
      if (!tight[e]) continue;
      ++before;
      // Reduced-cost fixing: every path through e has relaxation value >= rc_value + rc[e].
      const bool rc_out = use_rc && rc_value + rc[e] > keep + margin;
      if (!(c.Through(e) < cutoff) || rc_out) tight[e] = false;
      else ++kept;
    }
    if (kept > 0.5 * before) break;  // too little gone to change the relaxation much
    SolveResult tr;
    rc.clear();
    if (TargetReachable(g, c.s, c.t, tight)) {
      tr = Relaxation(g, c.s, c.t, tight, o, c.dl, c.integral, /*fallback_to_exact=*/false, &rc, &rc_value);
    } else {
      tr.status = SolveStatus::kInfeasible;
    }
    ++c.search_stats.tighten_rounds;
    c.search_stats.edges_pruned = std::max(c.search_stats.edges_pruned, before - kept);
    const bool proven = tr.status == SolveStatus::kInfeasible || std::isfinite(tr.lower_bound);
    if (!proven) break;
    const double tlb = tr.status == SolveStatus::kInfeasible ? kInf : tr.lower_bound;
    const double lb = std::max(r->lower_bound, std::min(best, tlb));
    Log(o, "tightening round " + std::to_string(round + 1) + ": " + std::to_string(kept) + " of " +
               std::to_string(before) + " edges kept, bound " + std::to_string(lb));
    if (tr.is_success() && tr.cost < best - 1e-9) {
      const std::string msg = r->message;
      r->path = tr.path;
      r->path_edges = tr.path_edges;
      r->points = tr.points;
      r->cost = tr.cost;
      r->flows = tr.flows;
      r->message = msg;
    }
    r->relaxation_cost = std::max(r->relaxation_cost, tr.relaxation_cost);
    r->stats.relaxation_ms += tr.stats.relaxation_ms;
    r->stats.restriction_ms += tr.stats.restriction_ms;
    r->lower_bound = lb;
    Finish(o, c.integral, r);
    current = tight;
  }
}

/// The search's and tightening's statistics into r's.
void CopySearchStats(const SolveStats& s, SolveStats* out) {
  out->search_checks = s.search_checks;
  out->search_expanded = s.search_expanded;
  out->edges_pruned = s.edges_pruned;
  out->search_settled = s.search_settled;
  out->warm_start_used = s.warm_start_used;
  out->changed_edges = s.changed_edges;
  out->search_ms = s.search_ms;
  out->reach_ms = s.reach_ms;
  out->reach_levels = s.reach_levels;
  out->reach_boxes = s.reach_boxes;
  out->tighten_rounds = s.tighten_rounds;
}

}  // namespace

SolveResult SolveShortestPath(const GraphOfConvexSets& g, VertexId s, VertexId t,
                              const SolveOptions& o) {
  Validate(g, s, t, o);
  const auto start = Clock::now();
  const Deadline dl(o.time_limit);
  SolveContext c{g, s, t, o, dl, std::vector<bool>(g.num_edges(), true)};
  for (EdgeId e = 0; e < g.num_edges(); ++e)
    if (g.edge(e).v == s || g.edge(e).u == t || g.edge(e).removed) c.active[e] = false;
  double pre_ms = 0;
  if (o.preprocessing) {
    const auto t0 = Clock::now();
    const auto removable = internal::PreprocessEdges(g, s, t, dl);
    for (EdgeId e = 0; e < g.num_edges(); ++e)
      if (removable[e]) c.active[e] = false;
    pre_ms = Ms(t0, Clock::now());
  }
  const int used = static_cast<int>(std::count(c.active.begin(), c.active.end(), true));
  SolveResult r;
  if (!TargetReachable(g, s, t, c.active)) {
    r.status = SolveStatus::kInfeasible;
    r.message = "the target cannot be reached from the source along any edge";
  } else {
    c.integral = o.integral_cost_bound && IntegralCosts(g, c.active);
    c.bounded = o.max_search_checks > 0;
    if (c.bounded) c.cost_lb = internal::EdgeCostLowerBounds(g);
    for (EdgeId e = 0; c.bounded && e < g.num_edges(); ++e)
      if (c.active[e] && !std::isfinite(c.cost_lb[e])) c.bounded = false;
    std::vector<bool> rest = c.active;
    internal::SearchOutcome so;
    if (c.bounded) so = PathSearch(c, &rest);
    if (so.settled) {
      c.search_stats.search_settled = true;
      SettledResult(c, so, &r);
    } else {
      std::vector<double> rc;   // reduced costs of the flows in the last relaxation (kRelaxation)
      double rc_value = -kInf;  // that relaxation's value
      RelaxAndRound(c, so, rest, &r, &rc, &rc_value);
      Tighten(c, rest, std::move(rc), rc_value, &r);
    }
  }
  CopySearchStats(c.search_stats, &r.stats);
  r.stats.vertices = g.num_vertices();
  r.stats.edges = g.num_edges();
  r.stats.edges_used = used;
  r.stats.preprocessing_ms = pre_ms;
  r.stats.total_ms = Ms(start, Clock::now());
  if (r.flows.empty()) r.flows.assign(g.num_edges(), 0.0);
  std::ostringstream msg;
  msg << ToString(r.status) << ": cost " << r.cost << ", lower bound " << r.lower_bound << ", gap "
      << r.gap << "; " << r.message;
  r.message = msg.str();
  Log(o, r.message);
  return r;
}

WarmStart MakeWarmStart(const GraphOfConvexSets& g, VertexId s, VertexId t, const SolveResult& r) {
  WarmStart w;
  w.revision = g.revision();
  w.source = s;
  w.target = t;
  if (r.is_success()) {
    w.path_edges = r.path_edges;
    w.points = r.points;
    w.cost = r.cost;
    w.lower_bound = r.lower_bound;
  } else if (r.status == SolveStatus::kInfeasible) {
    w.lower_bound = kInf;
  }
  return w;
}

SolveResult SolveRestriction(const GraphOfConvexSets& g, const std::vector<EdgeId>& path_edges,
                             const SolveOptions& o, bool with_nonconvex) {
  const auto start = Clock::now();
  for (EdgeId e : path_edges)
    if (e < 0 || e >= g.num_edges()) throw std::invalid_argument("SolveRestriction: unknown edge id " + std::to_string(e));
  for (EdgeId e : path_edges)
    if (g.edge(e).removed) throw std::invalid_argument("SolveRestriction: edge " + std::to_string(e) + " is removed");
  const auto out = internal::SolvePathRestriction(g, path_edges, o, with_nonconvex, o.time_limit);
  SolveResult r;
  r.stats.vertices = g.num_vertices();
  r.stats.edges = g.num_edges();
  if (out.status == internal::RestrictionOutcome::Status::kSolved) {
    FillPath(g, path_edges, out, &r);
    r.status = SolveStatus::kFeasible;
    if (with_nonconvex && !out.nonconvex_satisfied) {
      r.status = SolveStatus::kSolverFailure;
      r.message = "the non-convex constraints are not met";
    }
  } else {
    r.status = out.status == internal::RestrictionOutcome::Status::kInfeasible
                   ? SolveStatus::kInfeasible : SolveStatus::kSolverFailure;
  }
  r.stats.restriction_ms = r.stats.total_ms = Ms(start, Clock::now());
  return r;
}

}  // namespace gcs

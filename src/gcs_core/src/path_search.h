#pragma once
// Internal: best-first search over paths of a GCS, certified by combinatorial lower bounds.
//
// Every edge cost has a lower bound that does not depend on the continuous points (the constant
// terms; norm terms are >= 0). Shortest-path distances with these bounds give an admissible,
// consistent heuristic h(v) <= cost of any v-t path. A* runs over path prefixes (a prefix is a
// node of a search tree, not a vertex: feasibility depends on the whole history), keyed by
// f = (bound of the prefix's cost) + h(head), and keeps only prefixes whose convex restriction
// is feasible (one small LP each). min f over the open prefixes is a certified lower bound on
// every path not yet found, so when the first complete path has only constant costs it is
// optimal; with other costs the search continues until the bound meets the best cost.
//
// This is the forward-search idea of GCS* (Chia et al. 2024) with only sound pruning (no
// sampled domination checks), so every bound it reports is a proof.

#include <algorithm>
#include <cmath>
#include <vector>

#include "gcs_core/graph_of_convex_sets.h"
#include "gcs_core/solve_options.h"
#include "restriction.h"

namespace gcs::internal {
class ReachBoxes;
}

namespace gcs::internal {

/// Lower bound of edge e's cost over all points: the sum of its constant terms (linear costs
/// contribute their constant only when `a` is zero; otherwise the bound is unknown: -inf).
double EdgeCostLowerBound(const GraphOfConvexSets& g, EdgeId e);

/// Paths must cost less than this to improve on `best` by more than the optimality gap.
inline double Cutoff(double best, const SolveOptions& o) {
  return best - o.optimality_gap * std::max(std::abs(best), 1e-9);
}

/// EdgeCostLowerBound of every edge, indexed by edge id.
std::vector<double> EdgeCostLowerBounds(const GraphOfConvexSets& g);

/// Dijkstra distances over the active edges with edge lengths max(0, lower_bounds[e]) (from
/// EdgeCostLowerBounds): from root along the edges (forward) or against them (to root).
/// Unreachable vertices get +inf.
std::vector<double> BoundDistances(const GraphOfConvexSets& g, VertexId root,
                                   const std::vector<bool>& active,
                                   const std::vector<double>& lower_bounds, bool forward);

struct SearchOutcome {
  bool found = false;              ///< a feasible path (restriction solved, non-convex met)
  std::vector<EdgeId> path;
  RestrictionOutcome restriction;  ///< of `path`
  double lower_bound = -kInf;      ///< certified bound on every s-t path
  bool settled = false;            ///< proven optimal (within the gap) or proven infeasible
  int checks = 0;                  ///< prefix feasibility LPs solved
  int expanded = 0;                ///< prefixes expanded
  int extended = 0;                ///< checks settled by extending the parent's point (tiny LP)
  int bounded = 0;                 ///< checks settled by interval bound propagation (no LP)
};

/// What a warm start (SolveOptions::warm_start) proves for the edited graph, in the search's terms.
struct WarmSearch {
  /// Every s-t path that uses no `changed` edge costs at least this (the earlier solve's bound).
  double old_bound = -kInf;
  std::vector<bool> changed;       ///< per edge: added or changed since the earlier solve
  int num_changed = 0;
  /// Per vertex: a lower bound of the cost from it to t along a path that uses at least one
  /// changed edge (the combinatorial edge bounds; +inf if there is none).
  std::vector<double> h_changed;
  bool has_incumbent = false;      ///< the earlier path is still feasible (no edge removed or changed)
  std::vector<EdgeId> path;
  RestrictionOutcome restriction;  ///< of `path`: its earlier points and cost
};

/// h_changed of WarmSearch: backwards Dijkstra from the tails of the changed edges (each seeded
/// with its edge's bound + h of its head) over the active edges.
std::vector<double> ChangedDistances(const GraphOfConvexSets& g, const std::vector<bool>& active,
                                     const std::vector<bool>& changed,
                                     const std::vector<double>& lower_bounds,
                                     const std::vector<double>& h);

/// A* over path prefixes (see the file comment) with at most `max_checks` feasibility LPs.
/// `lower_bounds` from EdgeCostLowerBounds (all finite), `h` the BoundDistances to t. With
/// `reach`, each prefix is keyed by max(h, the reachability bound of its head's box). With
/// `warm`, the search starts from its incumbent (no greedy dive) and a prefix that has not used a
/// changed edge is keyed by min(max(old_bound, g + h'), g + max(h_changed(head), h')), h' its
/// usual heuristic: the least of what its completions avoiding changed edges and those through
/// one can cost.
SearchOutcome SearchPaths(const GraphOfConvexSets& g, VertexId s, VertexId t,
                          const std::vector<bool>& active, const std::vector<double>& lower_bounds,
                          const std::vector<double>& h, const SolveOptions& o, int max_checks,
                          double time_limit_s, const ReachBoxes* reach = nullptr,
                          const WarmSearch* warm = nullptr);

}  // namespace gcs::internal

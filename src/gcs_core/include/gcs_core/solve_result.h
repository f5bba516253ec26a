#pragma once
/// @file
/// @brief What SolveShortestPath returns: status, path, points, cost, bound, gap and statistics.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gcs_core/graph_of_convex_sets.h"

namespace gcs {

enum class SolveStatus {
  kOptimal,        ///< a path whose gap to the certified lower bound is within optimality_gap
  kFeasible,       ///< a feasible path, with a (possibly loose) lower bound
  kInfeasible,     ///< proven: no path from source to target satisfies the constraints
  kTimeLimit,      ///< time ran out before any feasible path was found
  kSolverFailure,  ///< an LP/MIP/NLP solver failed numerically
};

/// "optimal", "feasible", "infeasible", "time_limit", "solver_failure".
const char* ToString(SolveStatus status);

struct SolveStats {
  int vertices = 0;          ///< vertices of the graph
  int edges = 0;             ///< edges of the graph
  int edges_used = 0;        ///< edges left after dropping edges into s / out of t and preprocessing
  int lp_rows = 0;           ///< rows of the relaxation (or MIP) program, before cuts
  int lp_cols = 0;           ///< columns of the relaxation (or MIP) program
  int redundant_rows = 0;    ///< redundant vertex-set and edge rows left out (drop_redundant_rows)
  int cut_rounds = 0;        ///< rounds of tangent cuts (norm costs)
  int cuts = 0;              ///< tangent cuts added
  int lazy_cuts = 0;         ///< two-cycle cuts added to the relaxation because violated
  int paths_tried = 0;       ///< rounding trials run
  int paths_distinct = 0;    ///< distinct candidate paths found by rounding
  int paths_feasible = 0;    ///< candidate paths whose restriction was feasible (of those solved)
  /// candidate paths whose convex restriction was solved: the others could not beat the best
  /// one found (their bound from the constant costs was no lower) or the relaxation's bound
  /// was already reached
  int restrictions_solved = 0;
  long mip_nodes = 0;        ///< branch-and-bound nodes (exact mode)
  int search_checks = 0;     ///< prefix feasibility LPs of the path search
  int search_expanded = 0;   ///< prefixes the path search expanded
  int edges_pruned = 0;      ///< edges the search's bounds removed before the relaxation
  int tighten_rounds = 0;    ///< relaxations re-solved on graphs pruned by the best cost found
  bool search_settled = false; ///< the path search alone proved the result (no relaxation ran)
  /// SolveOptions::warm_start was used: 0 no, 1 with its bound only, 2 also with its path as the
  /// first incumbent
  int warm_start_used = 0;
  int changed_edges = 0;     ///< edges added or changed since the warm start's revision
  double build_ms = 0;       ///< building the program
  double preprocessing_ms = 0;
  double search_ms = 0;      ///< the path search (max_search_checks), reach_ms included
  double reach_ms = 0;       ///< building the reachability boxes (SolveOptions::reach_heuristic)
  int reach_levels = 0;      ///< cost levels the reachability boxes were built for
  int reach_boxes = 0;       ///< boxes per vertex in the last round of reachability boxes
  double relaxation_ms = 0;  ///< solving the relaxation (exact mode: the MIP)
  double rounding_ms = 0;    ///< sampling candidate paths
  double restriction_ms = 0; ///< convex (and non-convex) restrictions
  double total_ms = 0;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kSolverFailure;
  std::vector<VertexId> path;           ///< source ... target
  std::vector<EdgeId> path_edges;       ///< path.size() - 1 edges
  std::vector<Eigen::VectorXd> points;  ///< x_v for each vertex of `path`
  double cost = std::numeric_limits<double>::infinity();          ///< cost of the path
  double lower_bound = -std::numeric_limits<double>::infinity();  ///< certified
  double relaxation_cost = -std::numeric_limits<double>::infinity(); ///< raw relaxation value
  double gap = std::numeric_limits<double>::infinity();  ///< (cost - lower_bound) / max(|cost|, eps)
  std::vector<double> flows;            ///< relaxed (or binary) flow per edge id; 0 for dropped edges
  SolveStats stats;
  std::string message;                  ///< a human-readable summary or the reason of a failure

  [[nodiscard]] bool is_success() const {
    return status == SolveStatus::kOptimal || status == SolveStatus::kFeasible;
  }
};

}  // namespace gcs

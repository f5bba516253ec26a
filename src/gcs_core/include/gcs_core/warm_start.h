#pragma once
/// @file
/// @brief WarmStart: what a solve of a graph proved, kept for a re-solve after the graph is edited
/// (SolveOptions::warm_start; made by MakeWarmStart in shortest_path.h).

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace gcs {

/// The result of an earlier solve of the same graph object, for SolveShortestPath after edits
/// (GraphOfConvexSets::RemoveVertex, RemoveEdge, AddVertex, AddEdge, ...).
///
/// What it proves for the edited graph: every source-target path whose edges all have
/// revision <= `revision` (unchanged since the solve: vertex sets never change) was a path of the
/// solved graph, so it costs at least `lower_bound`; and `path_edges` with `points`, if none of
/// its edges was removed or changed, is still a feasible path of cost `cost`. The new solve
/// starts from that path as its incumbent and keys the prefixes that have not yet used a new or
/// changed edge by at least min(lower_bound, their best completion through one), so when the
/// edit leaves the old optimum alone the new proof is short. Stale or foreign data would make
/// the result wrong: make it with MakeWarmStart from a result of the same graph, source and
/// target (SolveShortestPath checks the source, target, revision and sizes and ignores a warm
/// start that does not fit).
struct WarmStart {
  std::uint64_t revision = 0;  ///< GraphOfConvexSets::revision() when it was solved
  int source = -1;             ///< the solve's source and target vertex ids
  int target = -1;
  std::vector<int> path_edges;            ///< its best path (empty: none found)
  std::vector<Eigen::VectorXd> points;    ///< x_v for each vertex of that path
  double cost = std::numeric_limits<double>::infinity();  ///< that path's cost
  /// Its certified bound on every source-target path of the solved graph (+inf: proven
  /// infeasible; -inf: nothing known).
  double lower_bound = -std::numeric_limits<double>::infinity();
};

}  // namespace gcs

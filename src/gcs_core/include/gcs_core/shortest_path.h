#pragma once
/// @file
/// @brief SolveShortestPath: the shortest path from a source to a target in a graph of convex sets.

#include "gcs_core/graph_of_convex_sets.h"
#include "gcs_core/solve_options.h"
#include "gcs_core/solve_result.h"

namespace gcs {

/// Finds a minimum-cost path source -> target with a point in each visited vertex's set such that
/// every edge constraint holds, minimizing the sum of the edge costs.
///
/// kRelaxation: the perspective formulation with continuous flows (flow conservation, degree <= 1,
/// spatial conservation, perspective of every set, constraint and cost, optional two-cycle cuts) is
/// solved as an LP with Clp (norm costs by tangent-plane outer approximation), then candidate paths
/// are sampled by flow-proportional random depth-first search (no revisits, duplicates dropped) and
/// each is solved by its convex restriction (Clp; Ipopt when it has norm costs or non-convex
/// constraints). The cheapest feasible candidate is returned with the relaxation's lower bound.
///
/// kExact: the same program with binary flows, solved by Cbc within options.time_limit.
///
/// Errors: a malformed problem (unknown ids, source == target, dimension mismatch) throws
/// std::invalid_argument with a message; solver outcomes are reported in SolveResult::status.
SolveResult SolveShortestPath(const GraphOfConvexSets& graph, VertexId source, VertexId target,
                              const SolveOptions& options = {});

/// What `result` (of SolveShortestPath(graph, source, target, ...)) proves, for a re-solve of the
/// same graph object after edits (SolveOptions::warm_start): the graph's revision, the path and
/// its points if the result has one, and the lower bound (+inf if it proved the problem
/// infeasible; -inf if it proved nothing, e.g. a time limit).
WarmStart MakeWarmStart(const GraphOfConvexSets& graph, VertexId source, VertexId target,
                        const SolveResult& result);

/// The convex restriction: the best points for a fixed path (a list of edges from source to
/// target), or status kInfeasible. Non-convex constraints are included (solved by Ipopt from the
/// convex optimum) only if `with_nonconvex`.
SolveResult SolveRestriction(const GraphOfConvexSets& graph, const std::vector<EdgeId>& path_edges,
                             const SolveOptions& options = {}, bool with_nonconvex = true);

/// Edges that cannot lie on any simple source-target path, by the two-flow LP test (sufficient,
/// not necessary). @returns a mask over edge ids, true = removable.
std::vector<bool> PreprocessShortestPath(const GraphOfConvexSets& graph, VertexId source,
                                         VertexId target);

}  // namespace gcs

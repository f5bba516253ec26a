#pragma once
// Internal: randomized rounding of relaxed flows into candidate paths.

#include <cstdint>
#include <functional>
#include <vector>

#include "gcs_core/graph_of_convex_sets.h"

namespace gcs::internal {

struct RoundingOutcome {
  std::vector<std::vector<EdgeId>> paths;  ///< distinct, each from source to target
  int trials = 0;
  int duplicates = 0;
};

/// Flow-proportional random depth-first searches from s (never revisiting a vertex, backtracking
/// at dead ends), deduplicated; stops after max_paths distinct paths or max_trials searches.
RoundingOutcome SamplePaths(const GraphOfConvexSets& g, VertexId s, VertexId t,
                            const std::vector<double>& flows, double flow_tolerance,
                            int max_paths, int max_trials, std::uint64_t seed);

/// A depth-first search that follows flow (largest first, edges above flow_tolerance) and
/// backtracks whenever `prefix_feasible` rejects the path so far (e.g. its convex restriction is
/// infeasible). Stops at the first complete feasible path or after `max_checks` calls.
std::vector<EdgeId> FeasibilityGuidedPath(
    const GraphOfConvexSets& g, VertexId s, VertexId t, const std::vector<double>& flows,
    double flow_tolerance, int max_checks,
    const std::function<bool(const std::vector<EdgeId>&)>& prefix_feasible, int* checks);

/// The path followed by always taking the largest-flow unvisited edge (with backtracking).
std::vector<EdgeId> GreedyPath(const GraphOfConvexSets& g, VertexId s, VertexId t,
                               const std::vector<double>& flows, double flow_tolerance);

}  // namespace gcs::internal

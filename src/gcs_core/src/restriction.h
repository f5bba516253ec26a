#pragma once
// Internal: the convex (and non-convex) restriction of a GCS to a fixed path.

#include <vector>

#include <Eigen/Core>

#include "gcs_core/graph_of_convex_sets.h"
#include "gcs_core/solve_options.h"
#include "lp.h"

namespace gcs::internal {

struct RestrictionOutcome {
  enum class Status { kSolved, kInfeasible, kFailed } status = Status::kFailed;
  std::vector<Eigen::VectorXd> points;  ///< one per path vertex
  double cost = kInf;
  bool nonconvex_satisfied = true;
};

/// Vertices of a path given by its edges (edges must chain: head of e_i = tail of e_{i+1}).
std::vector<VertexId> PathVertices(const GraphOfConvexSets& g, const std::vector<EdgeId>& edges);

RestrictionOutcome SolvePathRestriction(const GraphOfConvexSets& g,
                                        const std::vector<EdgeId>& edges,
                                        const SolveOptions& options, bool with_nonconvex,
                                        double time_limit_s);

}  // namespace gcs::internal

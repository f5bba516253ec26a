#pragma once
// Internal: PreprocessShortestPath with a deadline.

#include <vector>

#include "gcs_core/graph_of_convex_sets.h"
#include "deadline.h"

namespace gcs::internal {

/// PreprocessShortestPath's mask; past the deadline the edges not yet tested are kept (the test
/// only removes edges, so a partial mask is still valid).
std::vector<bool> PreprocessEdges(const GraphOfConvexSets& g, VertexId s, VertexId t,
                                  const Deadline& deadline);

}  // namespace gcs::internal

#pragma once
/// @file
/// @brief The graph of convex sets: vertices with polytopes, directed edges with linear
/// constraints and convex costs. A problem description only; solvers live in shortest_path.h.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "gcs_core/edge_cost.h"
#include "gcs_core/polytope.h"

namespace gcs {

using VertexId = int;
using EdgeId = int;

/// A vertex: a convex set X_v in which its point x_v must lie.
struct Vertex {
  std::string name;
  Polytope set;
  std::vector<EdgeId> out;  ///< edges leaving this vertex, in insertion order
  std::vector<EdgeId> in;   ///< edges entering this vertex, in insertion order
};

/// A directed edge (u, v). Its constraints and costs are functions of z = [x_u; x_v]
/// (size dim(u) + dim(v)).
struct Edge {
  VertexId u = -1;
  VertexId v = -1;
  std::string name;
  std::vector<Polytope> constraints;        ///< convex: enforced in every program
  std::vector<EdgeCost> costs;              ///< summed
  std::vector<MinNormConstraint> nonconvex;  ///< only in the final non-convex restriction
};

/// A graph of convex sets (Marcucci et al., "Shortest paths in graphs of convex sets").
///
/// Ids are dense indices in insertion order. The graph owns its sets. Not thread-safe for writing;
/// concurrent const use is fine.
class GraphOfConvexSets final {
 public:
  /// Adds a vertex with set `set`. @returns its id (0, 1, ...).
  VertexId AddVertex(Polytope set, std::string name = "");
  /// Adds the edge u -> v. @throws std::invalid_argument if u or v is not a vertex or u == v.
  EdgeId AddEdge(VertexId u, VertexId v, std::string name = "");
  /// Adds a convex constraint on z = [x_u; x_v].
  /// @throws std::invalid_argument if constraint.dim() != dim(u) + dim(v).
  void AddEdgeConstraint(EdgeId e, Polytope constraint);
  /// Adds a cost term on z = [x_u; x_v].
  /// @throws std::invalid_argument on a size mismatch.
  void AddEdgeCost(EdgeId e, EdgeCost cost);
  /// Adds a restriction-only non-convex constraint ||M z + m|| >= r.
  /// @throws std::invalid_argument on a size mismatch or r not finite.
  void AddEdgeNonconvexConstraint(EdgeId e, MinNormConstraint constraint);

  [[nodiscard]] int num_vertices() const { return static_cast<int>(vertices_.size()); }
  [[nodiscard]] int num_edges() const { return static_cast<int>(edges_.size()); }
  /// @throws std::out_of_range for an unknown id.
  [[nodiscard]] const Vertex& vertex(VertexId v) const { return vertices_.at(v); }
  /// @throws std::out_of_range for an unknown id.
  [[nodiscard]] const Edge& edge(EdgeId e) const { return edges_.at(e); }
  [[nodiscard]] const std::vector<Vertex>& vertices() const { return vertices_; }
  [[nodiscard]] const std::vector<Edge>& edges() const { return edges_; }
  /// dim(u) + dim(v) of edge e.
  [[nodiscard]] int edge_dim(EdgeId e) const;

  /// The edge's total cost at z = [x_u; x_v].
  [[nodiscard]] double EdgeCostValue(EdgeId e, const Eigen::Ref<const Eigen::VectorXd>& z) const;

 private:
  std::vector<Vertex> vertices_;
  std::vector<Edge> edges_;
};

}  // namespace gcs

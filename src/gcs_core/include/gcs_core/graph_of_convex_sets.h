#pragma once
/// @file
/// @brief The graph of convex sets: vertices with polytopes, directed edges with linear
/// constraints and convex costs. A problem description only; solvers live in shortest_path.h.

#include <cstdint>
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
  bool removed = false;     ///< RemoveVertex: no edge enters or leaves it; its id is never reused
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
  bool removed = false;     ///< RemoveEdge / RemoveVertex: in no adjacency list, in no program
  /// The graph's revision() right after the edge was added or last given a constraint or cost:
  /// an edge with revision <= r is exactly as it was at revision r (vertex sets never change).
  std::uint64_t revision = 0;
};

/// A graph of convex sets (Marcucci et al., "Shortest paths in graphs of convex sets").
///
/// Ids are dense indices in insertion order. The graph owns its sets. Not thread-safe for writing;
/// concurrent const use is fine.
///
/// Incremental edits: vertices and edges can be removed (their ids stay, marked `removed`, and are
/// never reused) and new ones added at any time; every change increments revision(), and each
/// edge records the revision of its last change. A solve remembers the revision it saw
/// (MakeWarmStart), so a later solve knows which edges are new or changed since then
/// (SolveOptions::warm_start) and reuses the rest of its proof.
class GraphOfConvexSets final {
 public:
  /// Adds a vertex with set `set`. @returns its id (0, 1, ...).
  VertexId AddVertex(Polytope set, std::string name = "");
  /// Adds the edge u -> v. @throws std::invalid_argument if u or v is not a vertex, is removed,
  /// or u == v.
  EdgeId AddEdge(VertexId u, VertexId v, std::string name = "");
  /// Removes edge e from its endpoints' adjacency lists and from every later program; its id
  /// stays (edge(e).removed). Removing a removed edge does nothing.
  /// @throws std::invalid_argument for an unknown id.
  void RemoveEdge(EdgeId e);
  /// Removes vertex v and every edge entering or leaving it; its id stays (vertex(v).removed) and
  /// no edge can be added to it. Removing a removed vertex does nothing.
  /// @throws std::invalid_argument for an unknown id.
  void RemoveVertex(VertexId v);
  /// Adds a convex constraint on z = [x_u; x_v].
  /// @throws std::invalid_argument if constraint.dim() != dim(u) + dim(v) or e is removed.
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
  /// Incremented by every change (vertex or edge added or removed, constraint or cost added);
  /// 0 for an empty graph.
  [[nodiscard]] std::uint64_t revision() const { return revision_; }
  /// Edges not removed (num_edges() counts removed ones too).
  [[nodiscard]] int num_live_edges() const { return num_edges() - removed_edges_; }

  /// The edge's total cost at z = [x_u; x_v].
  [[nodiscard]] double EdgeCostValue(EdgeId e, const Eigen::Ref<const Eigen::VectorXd>& z) const;

 private:
  void CheckLive(EdgeId e, const char* what) const;

  std::vector<Vertex> vertices_;
  std::vector<Edge> edges_;
  std::uint64_t revision_ = 0;
  int removed_edges_ = 0;
};

}  // namespace gcs

#include "gcs_core/graph_of_convex_sets.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace gcs {
namespace {

std::string Mismatch(const std::string& what, Eigen::Index expected, Eigen::Index got) {
  return what + ": expected " + std::to_string(expected) + ", got " + std::to_string(got);
}

}  // namespace

void GraphOfConvexSets::CheckLive(EdgeId e, const char* what) const {
  if (edge(e).removed)
    throw std::invalid_argument(std::string(what) + ": edge " + std::to_string(e) + " is removed");
}

// ---------------------------------------------------------------- EdgeCost
EdgeCost EdgeCost::Constant(double c) {
  if (!std::isfinite(c) || c < 0)
    throw std::invalid_argument("EdgeCost::Constant: the cost must be finite and >= 0, got " +
                                std::to_string(c));
  EdgeCost e;
  e.kind = Kind::kConstant;
  e.c = c;
  return e;
}

EdgeCost EdgeCost::Linear(Eigen::VectorXd a, double c) {
  if (!a.allFinite() || !std::isfinite(c))
    throw std::invalid_argument("EdgeCost::Linear: coefficients must be finite");
  EdgeCost e;
  e.kind = Kind::kLinear;
  e.a = std::move(a);
  e.c = c;
  return e;
}

static EdgeCost MakeNormCost(EdgeCost::Kind kind, Eigen::MatrixXd M, Eigen::VectorXd m,
                             const char* name) {
  if (m.size() == 0) m = Eigen::VectorXd::Zero(M.rows());
  if (m.size() != M.rows())
    throw std::invalid_argument(Mismatch(std::string(name) + ": size of m (rows of M)", M.rows(), m.size()));
  if (!M.allFinite() || !m.allFinite())
    throw std::invalid_argument(std::string(name) + ": M and m must be finite");
  EdgeCost e;
  e.kind = kind;
  e.M = std::move(M);
  e.m = std::move(m);
  return e;
}

EdgeCost EdgeCost::SquaredNorm(Eigen::MatrixXd M, Eigen::VectorXd m) {
  return MakeNormCost(Kind::kSquaredNorm, std::move(M), std::move(m), "EdgeCost::SquaredNorm");
}

EdgeCost EdgeCost::Norm(Eigen::MatrixXd M, Eigen::VectorXd m) {
  return MakeNormCost(Kind::kNorm, std::move(M), std::move(m), "EdgeCost::Norm");
}

int EdgeCost::input_size() const {
  switch (kind) {
    case Kind::kConstant: return 0;
    case Kind::kLinear: return static_cast<int>(a.size());
    default: return static_cast<int>(M.cols());
  }
}

double EdgeCost::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  if (kind != Kind::kConstant && z.size() != input_size())
    throw std::invalid_argument(Mismatch("EdgeCost::Evaluate: size of z", input_size(), z.size()));
  switch (kind) {
    case Kind::kConstant: return c;
    case Kind::kLinear: return a.dot(z) + c;
    case Kind::kSquaredNorm: return (M * z + m).squaredNorm();
    case Kind::kNorm: return (M * z + m).norm();
  }
  return 0.0;
}

Eigen::VectorXd EdgeCost::Gradient(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  switch (kind) {
    case Kind::kConstant: return Eigen::VectorXd::Zero(z.size());
    case Kind::kLinear: return a;
    case Kind::kSquaredNorm: return 2.0 * M.transpose() * (M * z + m);
    case Kind::kNorm: {
      const Eigen::VectorXd r = M * z + m;
      const double n = r.norm();
      if (n < 1e-12) return Eigen::VectorXd::Zero(z.size());
      return M.transpose() * (r / n);
    }
  }
  return Eigen::VectorXd::Zero(z.size());
}

double MinNormConstraint::Margin(const Eigen::Ref<const Eigen::VectorXd>& z) const {
  return (M * z + m).norm() - r;
}

// ---------------------------------------------------------------- Graph
VertexId GraphOfConvexSets::AddVertex(Polytope set, std::string name) {
  if (name.empty()) name = "v" + std::to_string(vertices_.size());
  vertices_.push_back(Vertex{std::move(name), std::move(set), {}, {}, false});
  ++revision_;
  return static_cast<VertexId>(vertices_.size()) - 1;
}

EdgeId GraphOfConvexSets::AddEdge(VertexId u, VertexId v, std::string name) {
  if (u < 0 || u >= num_vertices() || v < 0 || v >= num_vertices())
    throw std::invalid_argument("AddEdge: unknown vertex id (" + std::to_string(u) + ", " +
                                std::to_string(v) + ") in a graph of " +
                                std::to_string(num_vertices()) + " vertices");
  if (u == v) throw std::invalid_argument("AddEdge: self-loop on vertex " + std::to_string(u));
  if (vertices_[u].removed || vertices_[v].removed)
    throw std::invalid_argument("AddEdge: vertex " + std::to_string(vertices_[u].removed ? u : v) +
                                " is removed");
  const EdgeId e = num_edges();
  if (name.empty()) name = vertices_[u].name + "->" + vertices_[v].name;
  edges_.push_back(Edge{u, v, std::move(name), {}, {}, {}, false, ++revision_});
  vertices_[u].out.push_back(e);
  vertices_[v].in.push_back(e);
  return e;
}

void GraphOfConvexSets::RemoveEdge(EdgeId e) {
  if (e < 0 || e >= num_edges())
    throw std::invalid_argument("RemoveEdge: unknown edge id " + std::to_string(e));
  Edge& ed = edges_[e];
  if (ed.removed) return;
  auto erase = [e](std::vector<EdgeId>* list) {
    list->erase(std::remove(list->begin(), list->end(), e), list->end());
  };
  erase(&vertices_[ed.u].out);
  erase(&vertices_[ed.v].in);
  ed.removed = true;
  ++removed_edges_;
  ++revision_;
}

void GraphOfConvexSets::RemoveVertex(VertexId v) {
  if (v < 0 || v >= num_vertices())
    throw std::invalid_argument("RemoveVertex: unknown vertex id " + std::to_string(v));
  if (vertices_[v].removed) return;
  // Copies: RemoveEdge edits these lists.
  const std::vector<EdgeId> out = vertices_[v].out, in = vertices_[v].in;
  for (EdgeId e : out) RemoveEdge(e);
  for (EdgeId e : in) RemoveEdge(e);
  vertices_[v].removed = true;
  ++revision_;
}

int GraphOfConvexSets::edge_dim(EdgeId e) const {
  const Edge& ed = edge(e);
  return vertices_[ed.u].set.dim() + vertices_[ed.v].set.dim();
}

void GraphOfConvexSets::AddEdgeConstraint(EdgeId e, Polytope constraint) {
  const int n = edge_dim(e);
  if (constraint.dim() != n)
    throw std::invalid_argument(Mismatch("AddEdgeConstraint on edge " + edge(e).name +
                                         ": dimension of the constraint (dim u + dim v)",
                                         n, constraint.dim()));
  CheckLive(e, "AddEdgeConstraint");
  edges_[e].constraints.push_back(std::move(constraint));
  edges_[e].revision = ++revision_;
}

void GraphOfConvexSets::AddEdgeCost(EdgeId e, EdgeCost cost) {
  const int n = edge_dim(e);
  if (cost.kind != EdgeCost::Kind::kConstant && cost.input_size() != n)
    throw std::invalid_argument(Mismatch("AddEdgeCost on edge " + edge(e).name +
                                         ": input size of the cost (dim u + dim v)",
                                         n, cost.input_size()));
  CheckLive(e, "AddEdgeCost");
  edges_[e].costs.push_back(std::move(cost));
  edges_[e].revision = ++revision_;
}

void GraphOfConvexSets::AddEdgeNonconvexConstraint(EdgeId e, MinNormConstraint c) {
  const int n = edge_dim(e);
  if (c.M.cols() != n)
    throw std::invalid_argument(Mismatch("AddEdgeNonconvexConstraint on edge " + edge(e).name +
                                         ": columns of M (dim u + dim v)", n, c.M.cols()));
  if (c.m.size() == 0) c.m = Eigen::VectorXd::Zero(c.M.rows());
  if (c.m.size() != c.M.rows())
    throw std::invalid_argument(Mismatch("AddEdgeNonconvexConstraint: size of m", c.M.rows(), c.m.size()));
  if (!std::isfinite(c.r) || !c.M.allFinite() || !c.m.allFinite())
    throw std::invalid_argument("AddEdgeNonconvexConstraint: M, m and r must be finite");
  CheckLive(e, "AddEdgeNonconvexConstraint");
  edges_[e].nonconvex.push_back(std::move(c));
  edges_[e].revision = ++revision_;
}

double GraphOfConvexSets::EdgeCostValue(EdgeId e, const Eigen::Ref<const Eigen::VectorXd>& z) const {
  double total = 0;
  for (const auto& c : edge(e).costs) total += c.Evaluate(z);
  return total;
}

}  // namespace gcs

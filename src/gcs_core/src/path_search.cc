#include "path_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <queue>
#include <tuple>

#include "bounds.h"
#include "lp.h"
#include "reach_boxes.h"

namespace gcs::internal {

double EdgeCostLowerBound(const GraphOfConvexSets& g, EdgeId e) {
  double lb = 0.0;
  for (const auto& c : g.edge(e).costs) {
    switch (c.kind) {
      case EdgeCost::Kind::kConstant: lb += c.c; break;
      case EdgeCost::Kind::kLinear:
        if (c.a.size() > 0 && c.a.cwiseAbs().maxCoeff() > 0.0) return -kInf;
        lb += c.c;
        break;
      case EdgeCost::Kind::kSquaredNorm:
      case EdgeCost::Kind::kNorm: break;  // >= 0
    }
  }
  return lb;
}

std::vector<double> EdgeCostLowerBounds(const GraphOfConvexSets& g) {
  std::vector<double> lb(g.num_edges());
  for (EdgeId e = 0; e < g.num_edges(); ++e) lb[e] = EdgeCostLowerBound(g, e);
  return lb;
}

std::vector<double> BoundDistances(const GraphOfConvexSets& g, VertexId root,
                                   const std::vector<bool>& active,
                                   const std::vector<double>& lower_bounds, bool forward) {
  std::vector<double> d(g.num_vertices(), kInf);
  using Item = std::pair<double, VertexId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  d[root] = 0.0;
  q.push({0.0, root});
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (EdgeId e : forward ? g.vertex(v).out : g.vertex(v).in) {
      if (!active[e]) continue;
      const double c = std::max(0.0, lower_bounds[e]);
      const VertexId w = forward ? g.edge(e).v : g.edge(e).u;
      if (dv + c < d[w]) {
        d[w] = dv + c;
        q.push({d[w], w});
      }
    }
  }
  return d;
}

std::vector<double> ChangedDistances(const GraphOfConvexSets& g, const std::vector<bool>& active,
                                     const std::vector<bool>& changed,
                                     const std::vector<double>& lower_bounds,
                                     const std::vector<double>& h) {
  std::vector<double> d(g.num_vertices(), kInf);
  using Item = std::pair<double, VertexId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (EdgeId e = 0; e < g.num_edges(); ++e) {
    if (!active[e] || !changed[e]) continue;
    const VertexId u = g.edge(e).u;
    const double du = std::max(0.0, lower_bounds[e]) + h[g.edge(e).v];
    if (du < d[u]) {
      d[u] = du;
      q.push({du, u});
    }
  }
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (EdgeId e : g.vertex(v).in) {
      if (!active[e]) continue;
      const VertexId u = g.edge(e).u;
      const double du = dv + std::max(0.0, lower_bounds[e]);
      if (du < d[u]) {
        d[u] = du;
        q.push({du, u});
      }
    }
  }
  return d;
}

namespace {

using Clock = std::chrono::steady_clock;

void AppendSetRows(const Polytope& set, const std::vector<int>& cols, std::vector<SparseRow>* rows) {
  auto row = [&](const auto& coeffs, int i, double lo, double hi) {
    SparseRow r;
    r.lo = lo;
    r.hi = hi;
    for (int j = 0; j < set.dim(); ++j)
      if (coeffs(i, j) != 0.0) {
        r.cols.push_back(cols[j]);
        r.vals.push_back(coeffs(i, j));
      }
    rows->push_back(std::move(r));
  };
  for (int i = 0; i < set.num_inequalities(); ++i) row(set.A(), i, -kInf, set.b()(i));
  for (int i = 0; i < set.num_equalities(); ++i) row(set.C(), i, set.d()(i), set.d()(i));
}

struct Node {
  int parent = -1;
  EdgeId edge = -1;  // edge from the parent's head (-1 at the root)
  VertexId head = -1;
  double g = 0.0;    // lower bound of the prefix's cost
  double f = 0.0;    // g + h(head)
  int first_col = 0; // the head's point in the LP while the node is on the LP stack
  int rows_end = 0, cols_end = 0;
  Eigen::VectorXd point;  // the head's point in some feasible solution of the prefix (once checked)
  Eigen::VectorXd lo, hi; // a box containing every feasible head point of the prefix
  bool fresh = false;     // the prefix uses an edge changed since the warm start
};

Node MakeNode(int parent, EdgeId edge, VertexId head, double g, double f) {
  Node n;
  n.parent = parent;
  n.edge = edge;
  n.head = head;
  n.g = g;
  n.f = f;
  return n;
}

// Bound propagation on the rows of X_v and of edge e over z = [x_u; x_v], tightening both boxes.
// Returns false if a box becomes empty, which proves that no x_u in the u-box and x_v satisfy
// the rows: the prefix is infeasible.
bool Propagate(const GraphOfConvexSets& g, EdgeId e, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  const Edge& ed = g.edge(e);
  const int nu = g.vertex(ed.u).set.dim();
  const Polytope& set = g.vertex(ed.v).set;
  for (int sweep = 0; sweep < 3; ++sweep) {
    if (!PropagateSet(set, nu, lo, hi)) return false;
    for (const auto& c : ed.constraints)
      if (!PropagateSet(c, 0, lo, hi)) return false;
  }
  return true;
}

// The box of x_v over edge e = (u, v) when x_u lies in [ulo, uhi] (Propagate over the rows of X_v
// and of e); false if it is empty, which proves every prefix ending in e infeasible.
bool HeadBox(const GraphOfConvexSets& g, EdgeId e, const Eigen::VectorXd& ulo,
             const Eigen::VectorXd& uhi, Eigen::VectorXd* vlo, Eigen::VectorXd* vhi) {
  const int nu = static_cast<int>(ulo.size());
  const int nv = g.vertex(g.edge(e).v).set.dim();
  Eigen::VectorXd lo(nu + nv), hi(nu + nv);
  lo << ulo, Eigen::VectorXd::Constant(nv, -kInf);
  hi << uhi, Eigen::VectorXd::Constant(nv, kInf);
  if (!Propagate(g, e, &lo, &hi)) return false;
  *vlo = lo.tail(nv);
  *vhi = hi.tail(nv);
  return true;
}

// A point x_v of X_v with (x_u, x_v) in every constraint of edge e, x_u fixed: a small LP over
// x_v alone (its rows are the set's and the edge's with x_u moved to the right-hand side).
std::optional<Eigen::VectorXd> Extend(const GraphOfConvexSets& g, EdgeId e, const Eigen::VectorXd& xu) {
  const Edge& ed = g.edge(e);
  const Polytope& set = g.vertex(ed.v).set;
  const int nu = static_cast<int>(xu.size()), nv = set.dim();
  LinearProgram lp;
  for (int j = 0; j < nv; ++j) lp.AddVariable(-kInf, kInf);
  auto rows = [&](const Eigen::MatrixXd& M, const Eigen::VectorXd& rhs, bool equality, int offset) {
    for (int i = 0; i < M.rows(); ++i) {
      double shift = 0.0;
      for (int j = 0; j < offset; ++j) shift += M(i, j) * xu(j);
      const double r = rhs(i) - shift;
      const int row = lp.AddRow(equality ? r : -kInf, r);
      for (int j = 0; j < nv; ++j) lp.Add(row, j, M(i, offset + j));
    }
  };
  rows(set.A(), set.b(), false, 0);
  rows(set.C(), set.d(), true, 0);
  for (const auto& c : ed.constraints) {
    rows(c.A(), c.b(), false, nu);
    rows(c.C(), c.d(), true, nu);
  }
  if (lp.num_rows() == 0) return Eigen::VectorXd::Zero(nv);
  const LpSolution sol = SolveLp(lp);
  if (sol.status != LpStatus::kOptimal) return std::nullopt;
  return Eigen::Map<const Eigen::VectorXd>(sol.x.data(), nv);
}

// The LP of the prefix ending at the top of `stack`, kept in sync with the search tree.
class PrefixLp {
 public:
  PrefixLp(const GraphOfConvexSets& g, std::vector<Node>* nodes) : g_(g), nodes_(*nodes) {}

  int cheap = 0;   // checks settled by extending the parent's point
  int pruned = 0;  // checks settled by interval bounds

  // Feasibility of the prefix root..n. First the cheap way: extend the parent's known point by
  // one vertex (sound: the parent's solution with this point appended is feasible). Otherwise the
  // whole prefix LP, warm-started on the stack.
  LpStatus Check(int n, double time_limit_s) {
    if (nodes_[n].lo.size() > 0) {
      // The box was propagated when the node was made (SearchPaths' expand).
    } else if (nodes_[n].parent >= 0 && nodes_[nodes_[n].parent].lo.size() > 0) {
      // Interval bounds first: an empty box proves the prefix infeasible without an LP.
      const Node& parent = nodes_[nodes_[n].parent];
      if (!HeadBox(g_, nodes_[n].edge, parent.lo, parent.hi, &nodes_[n].lo, &nodes_[n].hi)) {
        ++pruned;
        return LpStatus::kInfeasible;
      }
    } else if (nodes_[n].parent < 0) {
      const int nv = g_.vertex(nodes_[n].head).set.dim();
      nodes_[n].lo = Eigen::VectorXd::Constant(nv, -kInf);
      nodes_[n].hi = Eigen::VectorXd::Constant(nv, kInf);
      for (int sweep = 0; sweep < 3; ++sweep)
        if (!PropagateSet(g_.vertex(nodes_[n].head).set, 0, &nodes_[n].lo, &nodes_[n].hi))
          return LpStatus::kInfeasible;
    }
    if (nodes_[n].parent >= 0 && nodes_[nodes_[n].parent].point.size() > 0) {
      auto x = Extend(g_, nodes_[n].edge, nodes_[nodes_[n].parent].point);
      if (x) {
        nodes_[n].point = std::move(*x);
        ++cheap;
        return LpStatus::kOptimal;
      }
    }
    const LpStatus st = Full(n, time_limit_s);
    if (st == LpStatus::kOptimal) {
      const std::vector<double> x = lp_.solution();
      const int dim = g_.vertex(nodes_[n].head).set.dim();
      nodes_[n].point = Eigen::Map<const Eigen::VectorXd>(x.data() + nodes_[n].first_col, dim);
    }
    return st;
  }

 private:
  // Makes the LP hold exactly the chain root..n and solves it.
  LpStatus Full(int n, double time_limit_s) {
    std::vector<int> chain;
    for (int k = n; k >= 0; k = nodes_[k].parent) chain.push_back(k);
    std::reverse(chain.begin(), chain.end());
    size_t common = 0;
    while (common < chain.size() && common < stack_.size() && chain[common] == stack_[common]) ++common;
    if (common < stack_.size()) {
      const int rows = common == 0 ? 0 : nodes_[stack_[common - 1]].rows_end;
      const int cols = common == 0 ? 0 : nodes_[stack_[common - 1]].cols_end;
      lp_.Truncate(rows, cols);
      stack_.resize(common);
    }
    for (size_t k = common; k < chain.size(); ++k) Push(chain[k]);
    return lp_.Solve(time_limit_s);
  }

  void Push(int n) {
    Node& node = nodes_[n];
    const Polytope& set = g_.vertex(node.head).set;
    node.first_col = lp_.AddColumns(set.dim(), -kInf, kInf);
    std::vector<int> cols(set.dim());
    for (int j = 0; j < set.dim(); ++j) cols[j] = node.first_col + j;
    std::vector<SparseRow> rows;
    AppendSetRows(set, cols, &rows);
    if (node.edge >= 0) {
      const Node& parent = nodes_[node.parent];
      const int nu = g_.vertex(parent.head).set.dim();
      std::vector<int> ecols(nu + set.dim());
      for (int j = 0; j < nu; ++j) ecols[j] = parent.first_col + j;
      for (int j = 0; j < set.dim(); ++j) ecols[nu + j] = node.first_col + j;
      for (const auto& c : g_.edge(node.edge).constraints) AppendSetRows(c, ecols, &rows);
    }
    lp_.AddRows(rows);
    node.rows_end = lp_.num_rows();
    node.cols_end = lp_.num_cols();
    stack_.push_back(n);
  }

  const GraphOfConvexSets& g_;
  std::vector<Node>& nodes_;
  IncrementalLp lp_;
  std::vector<int> stack_;
};

}  // namespace

SearchOutcome SearchPaths(const GraphOfConvexSets& g, VertexId s, VertexId t,
                          const std::vector<bool>& active, const std::vector<double>& lower_bounds,
                          const std::vector<double>& h, const SolveOptions& o, int max_checks,
                          double time_limit_s, const ReachBoxes* reach, const WarmSearch* warm) {
  const auto start = Clock::now();
  // The key of a prefix of cost bound gp whose completions cost at least hv (WarmSearch: the
  // least of its completions avoiding changed edges and those through one).
  auto key = [&](double gp, double hv, VertexId head, bool fresh) {
    if (warm == nullptr || fresh) return gp + hv;
    return std::min(std::max(warm->old_bound, gp + hv), gp + std::max(warm->h_changed[head], hv));
  };
  auto remaining = [&] {
    return time_limit_s - std::chrono::duration<double>(Clock::now() - start).count();
  };
  SearchOutcome out;
  std::vector<Node> nodes;
  nodes.push_back(MakeNode(-1, -1, s, 0.0, reach != nullptr ? std::max(h[s], reach->VertexBound(s)) : h[s]));
  if (o.cost_to_go) {
    // The root's box (the source set's, by propagation) for the caller's cost-to-go.
    Node& root = nodes.back();
    const Polytope& set = g.vertex(s).set;
    root.lo = Eigen::VectorXd::Constant(set.dim(), -kInf);
    root.hi = Eigen::VectorXd::Constant(set.dim(), kInf);
    bool empty = false;
    for (int sweep = 0; sweep < 3 && !empty; ++sweep) empty = !PropagateSet(set, 0, &root.lo, &root.hi);
    if (empty) {
      out.lower_bound = kInf;
      out.settled = true;
      return out;
    }
    root.f = std::max(root.f, o.cost_to_go(s, root.lo, root.hi));
  }
  nodes[0].f = key(0.0, nodes[0].f, s, false);
  if (!std::isfinite(nodes[0].f) && !(warm != nullptr && warm->has_incumbent)) {
    out.lower_bound = kInf;  // no completion at all
    out.settled = true;
    return out;
  }
  // Open prefixes: smallest f first; ties: the larger g (nearer the target), then the newest
  // (depth-first among equals, which also keeps the LP stack short).
  auto worse = [&](int a, int b) {
    const Node &na = nodes[a], &nb = nodes[b];
    return std::make_tuple(na.f, -na.g, -a) > std::make_tuple(nb.f, -nb.g, -b);
  };
  std::priority_queue<int, std::vector<int>, decltype(worse)> open(worse);
  PrefixLp lp(g, &nodes);
  double best = kInf;       // cost of the best path found
  double pruned_min = kInf; // smallest f of the prefixes dropped for not beating `best`
  auto cutoff = [&] { return Cutoff(best, o); };
  bool stopped = false;
  int boxed_out = 0;  // children proven infeasible by their box when made
  std::vector<bool> on_chain(g.num_vertices(), false);
  auto path_of = [&](int n) {
    std::vector<EdgeId> path;
    for (int k = n; nodes[k].parent >= 0; k = nodes[k].parent) path.push_back(nodes[k].edge);
    std::reverse(path.begin(), path.end());
    return path;
  };
  auto try_complete = [&](int n) {
    std::vector<EdgeId> path = path_of(n);
    bool nonconvex = false;
    for (EdgeId e : path) nonconvex = nonconvex || !g.edge(e).nonconvex.empty();
    auto r = SolvePathRestriction(g, path, o, nonconvex, remaining());
    if (r.status == RestrictionOutcome::Status::kSolved && r.nonconvex_satisfied && r.cost < best) {
      best = r.cost;
      out.found = true;
      out.path = std::move(path);
      out.restriction = std::move(r);
      return true;
    }
    return false;
  };
  // Appends a node for every child of prefix n that may lead to the target without revisiting a
  // vertex and hands each to add(child), which may drop it again (it is the last node). The
  // nodes vector grows: hold no reference into it across the call.
  auto expand = [&](int n, auto&& add) {
    const VertexId head = nodes[n].head;
    const double g0 = nodes[n].g;
    for (int k = n; k >= 0; k = nodes[k].parent) on_chain[nodes[k].head] = true;
    for (EdgeId e : g.vertex(head).out) {
      const VertexId v = g.edge(e).v;
      if (!active[e] || on_chain[v] || !std::isfinite(h[v])) continue;
      const double gc = g0 + std::max(0.0, lower_bounds[e]);
      double hv = h[v];
      Node child = MakeNode(n, e, v, gc, gc + hv);
      child.fresh = nodes[n].fresh || (warm != nullptr && warm->changed[e]);
      if ((reach != nullptr || o.cost_to_go) && nodes[n].lo.size() > 0) {
        // The child's box now (the check would propagate it anyway), and the reachability
        // bound and the caller's cost-to-go of the points in it.
        if (!HeadBox(g, e, nodes[n].lo, nodes[n].hi, &child.lo, &child.hi)) {
          ++boxed_out;
          continue;
        }
        if (reach != nullptr) hv = std::max(hv, reach->Bound(v, child.lo, child.hi));
        if (o.cost_to_go) hv = std::max(hv, o.cost_to_go(v, child.lo, child.hi));
        if (!std::isfinite(hv)) {
          ++boxed_out;
          continue;
        }
      }
      child.f = key(gc, hv, v, child.fresh);
      if (!std::isfinite(child.f)) {  // no completion (warm start: none avoids or uses a change)
        ++boxed_out;
        continue;
      }
      nodes.push_back(std::move(child));
      add(static_cast<int>(nodes.size()) - 1);
    }
    for (int k = n; k >= 0; k = nodes[k].parent) on_chain[nodes[k].head] = false;
  };

  if (warm != nullptr && warm->has_incumbent) {
    // The earlier solve's path is still feasible, with its points and cost.
    best = warm->restriction.cost;
    out.found = true;
    out.path = warm->path;
    out.restriction = warm->restriction;
  }

  // 1. A greedy search for a first path (an upper bound that lets A* and the caller prune):
  // weighted A* (key g + 3 h), which goes for the target but, unlike a depth-first dive, resumes
  // from the most promising open prefix anywhere in the tree after a dead end. A quarter of the
  // budget.
  if (h[s] < kInf) {
    const int greedy_budget = max_checks / 4;
    auto greedy_key = [&](int n) { return nodes[n].g + 3.0 * (nodes[n].f - nodes[n].g); };
    auto later = [&](int a, int b) {
      return std::make_pair(greedy_key(a), -a) > std::make_pair(greedy_key(b), -b);
    };
    std::priority_queue<int, std::vector<int>, decltype(later)> frontier(later);
    frontier.push(0);
    while (!frontier.empty() && !out.found && out.checks < greedy_budget && remaining() > 0.0) {
      const int n = frontier.top();
      frontier.pop();
      ++out.checks;
      if (lp.Check(n, remaining()) != LpStatus::kOptimal) continue;
      if (nodes[n].head == t) {
        try_complete(n);
        continue;
      }
      expand(n, [&](int c) { frontier.push(c); });
    }
  }

  // 2. A* over prefixes, pruned by the greedy search's cost.
  open.push(0);
  while (!open.empty()) {
    const int n = open.top();
    if (nodes[n].f >= cutoff()) break;
    if (out.checks >= max_checks || remaining() <= 0.0) {
      stopped = true;
      break;
    }
    open.pop();
    ++out.checks;
    const LpStatus st = lp.Check(n, remaining());
    if (st == LpStatus::kTimeLimit || st == LpStatus::kError) {
      // Undecided prefix: keep its bound in the result, stop (the caller goes on from here).
      open.push(n);
      stopped = true;
      break;
    }
    if (st != LpStatus::kOptimal) continue;  // infeasible prefix: the whole subtree is gone
    if (nodes[n].head == t) {
      try_complete(n);
      continue;
    }
    ++out.expanded;
    expand(n, [&](int c) {
      if (nodes[c].f >= cutoff()) {  // cannot beat the best path: dropped, its bound kept
        pruned_min = std::min(pruned_min, nodes[c].f);
        nodes.pop_back();
      } else {
        open.push(c);
      }
    });
  }
  out.extended = lp.cheap;
  out.bounded = lp.pruned + boxed_out;
  const double open_min = open.empty() ? kInf : nodes[open.top()].f;
  out.lower_bound = std::min({best, pruned_min, open_min});
  out.settled = !stopped && (out.found ? out.lower_bound >= cutoff() : open.empty());
  if (!out.found && !stopped && open.empty()) out.lower_bound = kInf;  // proven infeasible
  return out;
}

}  // namespace gcs::internal

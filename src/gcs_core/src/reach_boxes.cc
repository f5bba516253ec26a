#include "reach_boxes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "bounds.h"

namespace gcs::internal {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

template <class A, class B>
bool Meets(const A& alo, const A& ahi, const B& blo, const B& bhi) {
  for (int j = 0; j < alo.size(); ++j) {
    const double tol = 1e-9 * (1.0 + std::abs(alo(j)) + std::abs(ahi(j)));
    if (alo(j) > bhi(j) + tol || blo(j) > ahi(j) + tol) return false;
  }
  return true;
}

// [alo, ahi] inside [blo, bhi] (up to a tolerance)?
bool Inside(const Eigen::VectorXd& alo, const Eigen::VectorXd& ahi, const Eigen::VectorXd& blo,
            const Eigen::VectorXd& bhi) {
  for (int j = 0; j < alo.size(); ++j) {
    const double tol = 1e-12 * (1.0 + std::abs(blo(j)) + std::abs(bhi(j)));
    if (alo(j) < blo(j) - tol || ahi(j) > bhi(j) + tol) return false;
  }
  return true;
}

// Sum of the side lengths, with unbounded sides counted by `scale` (the set box's finite sides).
double Size(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  double s = 0.0;
  for (int j = 0; j < lo.size(); ++j) {
    const double w = hi(j) - lo(j);
    s += std::isfinite(w) ? w : 1e6;
  }
  return s;
}

}  // namespace

ReachBoxes::ReachBoxes(const GraphOfConvexSets& g, VertexId t, const std::vector<bool>& active,
                       const std::vector<double>& lower_bounds, double unit, int max_level,
                       int max_boxes, const Deadline& deadline)
    : g_(g), unit_(unit), max_level_(max_level), max_boxes_(std::max(1, max_boxes)) {
  const int nv = g.num_vertices();
  set_box_.resize(nv);
  set_empty_.assign(nv, 0);
  current_.resize(nv);
  history_.resize(nv);
  for (VertexId v = 0; v < nv; ++v) {
    const Polytope& set = g.vertex(v).set;
    Box& b = set_box_[v];
    b.lo = Eigen::VectorXd::Constant(set.dim(), -kInfinity);
    b.hi = Eigen::VectorXd::Constant(set.dim(), kInfinity);
    for (int sweep = 0; sweep < 3 && !set_empty_[v]; ++sweep)
      if (!PropagateSet(set, 0, &b.lo, &b.hi)) set_empty_[v] = 1;
  }
  saturated_.assign(nv, 0);
  edge_rows_.resize(g.num_edges());
  // Edge weights, and the in-edges of every vertex grouped by weight.
  std::map<int, std::vector<std::vector<EdgeId>>> in_by_weight;  // weight -> vertex -> edges
  int max_weight = 0;
  for (EdgeId e = 0; e < g.num_edges(); ++e) {
    if (!active[e]) continue;
    const double c = std::max(0.0, lower_bounds[e]);
    const int w = static_cast<int>(std::floor(c / unit + 1e-9));
    max_weight = std::max(max_weight, w);
    const Edge& ed = g.edge(e);
    Rows& rows = edge_rows_[e];
    for (const auto& ec : ed.constraints) rows.Add(ec, 0);
    rows.Add(g.vertex(ed.v).set, g.vertex(ed.u).set.dim());
    rows.Add(g.vertex(ed.u).set, 0);
    auto& lists = in_by_weight[w];
    if (lists.empty()) lists.resize(nv);
    lists[g.edge(e).v].push_back(e);
  }
  std::vector<std::vector<VertexId>> grown_at;  // vertices whose union grew at each level
  const long long closure_budget = 20LL * (g.num_edges() + 1) * max_boxes_;
  std::vector<char> grown(nv, 0);
  Box pulled;
  long long deadline_checks = 0;
  for (int k = 0; k <= max_level; ++k) {
    grown_at.emplace_back();
    auto mark = [&](VertexId v) {
      if (!grown[v]) {
        grown[v] = 1;
        grown_at[k].push_back(v);
      }
    };
    if (k == 0 && !set_empty_[t] && Grow(t, set_box_[t], 0)) mark(t);
    // Edges of weight >= 1 into vertices whose union grew at level k - weight.
    for (const auto& [w, lists] : in_by_weight) {
      if (w == 0 || k - w < 0 || timed_out_) continue;
      for (VertexId head : grown_at[k - w]) {
        if ((++deadline_checks & 63) == 0 && deadline.expired()) {
          timed_out_ = true;
          break;
        }
        const Union* to = At(head, k - w);
        for (EdgeId e : lists[head])
          for (const Box& b : *to)
            if (b.born == k - w && !saturated_[g.edge(e).u] && Pull(e, b, &pulled) &&
                Grow(g.edge(e).u, pulled, k))
              mark(g.edge(e).u);
      }
    }
    // Zero-weight edges: a closure within level k, by a work list.
    auto zero = in_by_weight.find(0);
    if (zero != in_by_weight.end() && !timed_out_) {
      std::vector<VertexId> work = grown_at[k];
      long long pulls = 0;
      bool gave_up = false;
      while (!work.empty() && !gave_up) {
        const VertexId head = work.back();
        work.pop_back();
        const Union to = current_[head];  // a copy: Grow may change current_ of a cycle
        for (EdgeId e : zero->second[head]) {
          const VertexId tail = g.edge(e).u;
          for (const Box& b : to) {
            if (b.born != k || saturated_[tail]) continue;
            if (++pulls > closure_budget || ((pulls & 255) == 0 && deadline.expired())) {
              gave_up = true;
              break;
            }
            if (Pull(e, b, &pulled) && Grow(tail, pulled, k)) {
              mark(tail);
              work.push_back(tail);
            }
          }
          if (gave_up) break;
        }
      }
      if (gave_up) {
        // No fixpoint within the budget (a zero-weight cycle that keeps growing): every vertex
        // gets its whole set box from this level on, which contains R_k.
        for (VertexId v = 0; v < nv; ++v)
          if (!set_empty_[v] && Grow(v, set_box_[v], k)) mark(v);
      }
    }
    if (!timed_out_ && deadline.expired()) timed_out_ = true;
    if (timed_out_) {
      // Out of time: the whole set box at this level (contains R_k) and no further level (no
      // box can grow past its set's box), as at a fixpoint.
      for (VertexId v = 0; v < nv; ++v)
        if (!set_empty_[v] && Grow(v, set_box_[v], k)) mark(v);
    }
    for (VertexId v : grown_at[k]) {
      history_[v].emplace_back(k, current_[v]);
      grown[v] = 0;
    }
    levels_ = k + 1;
    if (timed_out_) {
      fixpoint_ = true;
      break;
    }
    bool quiet = true;
    for (int j = std::max(0, k - max_weight + 1); j <= k; ++j) quiet = quiet && grown_at[j].empty();
    if (k > 0 && quiet) {
      fixpoint_ = true;
      break;
    }
  }
  current_.clear();
  current_.shrink_to_fit();
}

void ReachBoxes::Rows::Add(const Polytope& p, int offset) {
  auto add = [&](const Eigen::MatrixXd& M, const Eigen::VectorXd& r, double sign) {
    for (int i = 0; i < M.rows(); ++i) {
      for (int j = 0; j < M.cols(); ++j) {
        if (M(i, j) == 0.0) continue;
        col.push_back(offset + j);
        val.push_back(sign * M(i, j));
      }
      rhs.push_back(sign * r(i));
      start.push_back(static_cast<int>(col.size()));
    }
  };
  add(p.A(), p.b(), 1.0);
  add(p.C(), p.d(), 1.0);
  add(p.C(), p.d(), -1.0);
}

// Interval bound propagation over the rows (as PropagateRows, on the non-zeros only).
bool ReachBoxes::Propagate(const Rows& rows, double* lo, double* hi, bool* changed) {
  const int n = static_cast<int>(rows.rhs.size());
  *changed = false;
  for (int i = 0; i < n; ++i) {
    const double b = rows.rhs[i];
    double minsum = 0.0;
    int inf_count = 0, inf_k = -1;
    for (int k = rows.start[i]; k < rows.start[i + 1]; ++k) {
      const double a = rows.val[k];
      const double m = a > 0 ? a * lo[rows.col[k]] : a * hi[rows.col[k]];
      if (std::isinf(m)) {
        ++inf_count;
        inf_k = k;
      } else {
        minsum += m;
      }
    }
    if (inf_count == 0 && minsum > b + 1e-9 * (1.0 + std::abs(b))) return false;
    if (inf_count > 1) continue;
    for (int k = rows.start[i]; k < rows.start[i + 1]; ++k) {
      if (inf_count == 1 && k != inf_k) continue;
      const double a = rows.val[k];
      const int j = rows.col[k];
      const double own = a > 0 ? a * lo[j] : a * hi[j];
      const double rest = inf_count == 1 ? minsum : minsum - own;
      const double bound = (b - rest) / a;
      // Only a tightening by more than a rounding error counts as a change.
      if (a > 0 && bound < hi[j] - 1e-12 * (1.0 + std::abs(bound))) {
        hi[j] = bound;
        *changed = true;
      } else if (a < 0 && bound > lo[j] + 1e-12 * (1.0 + std::abs(bound))) {
        lo[j] = bound;
        *changed = true;
      }
      if (lo[j] > hi[j] + 1e-9) return false;
    }
  }
  return true;
}

bool ReachBoxes::Pull(EdgeId e, const Box& to, Box* out) {
  ++propagations_;
  const Edge& ed = g_.edge(e);
  if (set_empty_[ed.u]) return false;
  const Box& from = set_box_[ed.u];
  const int nu = static_cast<int>(from.lo.size()), nw = static_cast<int>(to.lo.size());
  double lo[64], hi[64];
  std::vector<double> lo_big, hi_big;
  double* plo = lo;
  double* phi = hi;
  if (nu + nw > 64) {
    lo_big.resize(nu + nw);
    hi_big.resize(nu + nw);
    plo = lo_big.data();
    phi = hi_big.data();
  }
  for (int j = 0; j < nu; ++j) {
    plo[j] = from.lo(j);
    phi[j] = from.hi(j);
  }
  for (int j = 0; j < nw; ++j) {
    plo[nu + j] = to.lo(j);
    phi[nu + j] = to.hi(j);
  }
  // Up to three sweeps, fewer when one changes nothing (a fixpoint of the propagation).
  bool changed = true;
  for (int sweep = 0; sweep < 3 && changed; ++sweep)
    if (!Propagate(edge_rows_[e], plo, phi, &changed)) return false;
  out->lo = Eigen::Map<const Eigen::VectorXd>(plo, nu);
  out->hi = Eigen::Map<const Eigen::VectorXd>(phi, nu);
  return true;
}

bool ReachBoxes::Grow(VertexId v, const Box& add_in, int k) {
  Box add = add_in;
  add.born = k;
  Union& u = current_[v];
  for (const Box& b : u)
    if (Inside(add.lo, add.hi, b.lo, b.hi)) return false;
  u.erase(std::remove_if(u.begin(), u.end(),
                         [&](const Box& b) { return Inside(b.lo, b.hi, add.lo, add.hi); }),
          u.end());
  u.push_back(add);
  if (Inside(set_box_[v].lo, set_box_[v].hi, add.lo, add.hi)) saturated_[v] = 1;
  while (static_cast<int>(u.size()) > max_boxes_) {
    // Hull the pair whose hull adds the least size.
    size_t bi = 0, bj = 1;
    double best = kInfinity;
    for (size_t i = 0; i < u.size(); ++i)
      for (size_t j = i + 1; j < u.size(); ++j) {
        const double grow = Size(u[i].lo.cwiseMin(u[j].lo), u[i].hi.cwiseMax(u[j].hi)) -
                            std::max(Size(u[i].lo, u[i].hi), Size(u[j].lo, u[j].hi));
        if (grow < best) {
          best = grow;
          bi = i;
          bj = j;
        }
      }
    Box merged{u[bi].lo.cwiseMin(u[bj].lo), u[bi].hi.cwiseMax(u[bj].hi), k};
    u.erase(u.begin() + bj);
    u.erase(u.begin() + bi);
    u.erase(std::remove_if(u.begin(), u.end(),
                           [&](const Box& b) { return Inside(b.lo, b.hi, merged.lo, merged.hi); }),
            u.end());
    if (Inside(set_box_[v].lo, set_box_[v].hi, merged.lo, merged.hi)) saturated_[v] = 1;
    u.push_back(std::move(merged));
  }
  return true;
}

const ReachBoxes::Union* ReachBoxes::At(VertexId v, int k) const {
  const Union* found = nullptr;
  for (const auto& [level, u] : history_[v]) {
    if (level > k) break;
    found = &u;
  }
  return found;
}

double ReachBoxes::Bound(VertexId v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const {
  for (const auto& [level, u] : history_[v])
    for (const Box& b : u)
      if (Meets(b.lo, b.hi, lo, hi)) return unit_ * level;
  return fixpoint_ ? kInfinity : unit_ * (max_level_ + 1);
}

double ReachBoxes::VertexBound(VertexId v) const {
  if (set_empty_[v]) return kInfinity;
  return Bound(v, set_box_[v].lo, set_box_[v].hi);
}

}  // namespace gcs::internal

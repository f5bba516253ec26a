#include <algorithm>
#include <deque>

#include "gcs_core/shortest_path.h"
#include "deadline.h"
#include "lp.h"
#include "preprocessing.h"

namespace gcs {
namespace {

// Can `to` be reached from `from` without entering `banned` (and never through s again)?
bool Reachable(const GraphOfConvexSets& g, VertexId from, VertexId to, VertexId banned,
               EdgeId skip) {
  if (from == to) return true;
  std::vector<bool> seen(g.num_vertices(), false);
  std::deque<VertexId> q{from};
  seen[from] = true;
  if (banned >= 0) seen[banned] = true;
  while (!q.empty()) {
    const VertexId v = q.front();
    q.pop_front();
    for (EdgeId e : g.vertex(v).out) {
      if (e == skip) continue;
      const VertexId w = g.edge(e).v;
      if (seen[w]) continue;
      if (w == to) return true;
      seen[w] = true;
      q.push_back(w);
    }
  }
  return false;
}

}  // namespace

std::vector<bool> PreprocessShortestPath(const GraphOfConvexSets& g, VertexId s, VertexId t) {
  return internal::PreprocessEdges(g, s, t, internal::Deadline());
}

std::vector<bool> internal::PreprocessEdges(const GraphOfConvexSets& g, VertexId s, VertexId t,
                                            const Deadline& deadline) {
  using internal::kInf;
  const int E = g.num_edges();
  std::vector<bool> remove(E, false);
  for (EdgeId e = 0; e < E; ++e) {
    const Edge& ed = g.edge(e);
    if (ed.v == s || ed.u == t || ed.removed) remove[e] = true;
  }
  for (EdgeId e = 0; e < E; ++e) {
    if (remove[e]) continue;
    if (deadline.expired()) break;  // the edges not tested yet stay
    const Edge& ed = g.edge(e);
    // Cheap necessary condition first: s ~> u avoiding v, and v ~> t avoiding u.
    if (!Reachable(g, s, ed.u, ed.v, e) || !Reachable(g, ed.v, t, ed.u, e)) {
      remove[e] = true;
      continue;
    }
    // The two-flow LP: f from s to u, g from v to t, sharing in-degree <= 1, f never enters v.
    internal::LinearProgram lp;
    std::vector<int> f(E, -1), h(E, -1);
    for (EdgeId k = 0; k < E; ++k) {
      if (k == e || g.edge(k).removed || g.edge(k).v == s || g.edge(k).u == t) continue;
      f[k] = lp.AddVariable(0.0, 1.0);
      h[k] = lp.AddVariable(0.0, 1.0);
    }
    for (VertexId w = 0; w < g.num_vertices(); ++w) {
      const double rf = (w == s ? 1.0 : 0.0) - (w == ed.u ? 1.0 : 0.0);
      const double rh = (w == ed.v ? 1.0 : 0.0) - (w == t ? 1.0 : 0.0);
      const int cf = lp.AddRow(rf, rf), ch = lp.AddRow(rh, rh), deg = lp.AddRow(-kInf, 1.0);
      for (EdgeId k : g.vertex(w).out)
        if (f[k] >= 0) {
          lp.Add(cf, f[k], 1.0);
          lp.Add(ch, h[k], 1.0);
        }
      for (EdgeId k : g.vertex(w).in)
        if (f[k] >= 0) {
          lp.Add(cf, f[k], -1.0);
          lp.Add(ch, h[k], -1.0);
          lp.Add(deg, f[k], 1.0);
          lp.Add(deg, h[k], 1.0);
          if (w == ed.v) lp.col_hi[f[k]] = 0.0;
        }
    }
    // Stopped by the deadline, an LP proves nothing: the edge stays.
    if (internal::SolveLp(lp, deadline.remaining()).status == internal::LpStatus::kInfeasible) remove[e] = true;
  }
  return remove;
}

}  // namespace gcs

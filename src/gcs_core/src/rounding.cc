#include "rounding.h"

#include <algorithm>
#include <random>
#include <set>

namespace gcs::internal {
namespace {

// One depth-first search; `pick` chooses an index among the candidate edges.
template <typename Pick>
std::vector<EdgeId> Search(const GraphOfConvexSets& g, VertexId s, VertexId t,
                           const std::vector<double>& flows, double tol, Pick pick) {
  std::vector<bool> visited(g.num_vertices(), false);
  struct Frame {
    VertexId v;
    std::vector<EdgeId> candidates;
  };
  auto candidates_of = [&](VertexId v) {
    std::vector<EdgeId> c;
    for (EdgeId e : g.vertex(v).out)
      if (flows[e] > tol && !visited[g.edge(e).v]) c.push_back(e);
    return c;
  };
  std::vector<Frame> stack;
  std::vector<EdgeId> path;
  visited[s] = true;
  stack.push_back({s, candidates_of(s)});
  while (!stack.empty()) {
    Frame& top = stack.back();
    if (top.v == t) return path;
    // Drop candidates whose head was visited since the frame was made.
    top.candidates.erase(std::remove_if(top.candidates.begin(), top.candidates.end(),
                                        [&](EdgeId e) { return visited[g.edge(e).v]; }),
                         top.candidates.end());
    if (top.candidates.empty()) {  // dead end: backtrack (the vertex stays visited)
      stack.pop_back();
      if (!path.empty()) path.pop_back();
      continue;
    }
    const size_t k = pick(top.candidates);
    const EdgeId e = top.candidates[k];
    top.candidates.erase(top.candidates.begin() + static_cast<long>(k));
    const VertexId v = g.edge(e).v;
    visited[v] = true;
    path.push_back(e);
    stack.push_back({v, candidates_of(v)});
  }
  return {};
}

}  // namespace

RoundingOutcome SamplePaths(const GraphOfConvexSets& g, VertexId s, VertexId t,
                            const std::vector<double>& flows, double flow_tolerance,
                            int max_paths, int max_trials, std::uint64_t seed) {
  RoundingOutcome out;
  std::mt19937_64 rng(seed);
  std::set<std::vector<EdgeId>> seen;
  auto pick = [&](const std::vector<EdgeId>& c) {
    std::vector<double> w;
    w.reserve(c.size());
    for (EdgeId e : c) w.push_back(flows[e]);
    std::discrete_distribution<size_t> d(w.begin(), w.end());
    return d(rng);
  };
  while (out.trials < max_trials && static_cast<int>(out.paths.size()) < max_paths) {
    ++out.trials;
    std::vector<EdgeId> p = Search(g, s, t, flows, flow_tolerance, pick);
    if (p.empty()) continue;
    if (seen.insert(p).second)
      out.paths.push_back(std::move(p));
    else
      ++out.duplicates;
  }
  return out;
}

std::vector<EdgeId> FeasibilityGuidedPath(
    const GraphOfConvexSets& g, VertexId s, VertexId t, const std::vector<double>& flows,
    double flow_tolerance, int max_checks,
    const std::function<bool(const std::vector<EdgeId>&)>& prefix_feasible, int* checks) {
  std::vector<bool> on_path(g.num_vertices(), false);
  std::vector<EdgeId> path;
  int used = 0;
  // Recursive DFS over edges in decreasing flow; a vertex is free again after backtracking.
  std::function<bool(VertexId)> dfs = [&](VertexId v) {
    if (v == t) return true;
    std::vector<EdgeId> out;
    for (EdgeId e : g.vertex(v).out)
      if (flows[e] > flow_tolerance && !on_path[g.edge(e).v]) out.push_back(e);
    std::stable_sort(out.begin(), out.end(), [&](EdgeId a, EdgeId b) { return flows[a] > flows[b]; });
    for (EdgeId e : out) {
      if (used >= max_checks) return false;
      path.push_back(e);
      ++used;
      if (prefix_feasible(path)) {
        on_path[g.edge(e).v] = true;
        if (dfs(g.edge(e).v)) return true;
        on_path[g.edge(e).v] = false;
      }
      path.pop_back();
    }
    return false;
  };
  on_path[s] = true;
  const bool ok = dfs(s);
  if (checks != nullptr) *checks = used;
  return ok ? path : std::vector<EdgeId>{};
}

std::vector<EdgeId> GreedyPath(const GraphOfConvexSets& g, VertexId s, VertexId t,
                               const std::vector<double>& flows, double flow_tolerance) {
  auto pick = [&](const std::vector<EdgeId>& c) {
    size_t best = 0;
    for (size_t k = 1; k < c.size(); ++k)
      if (flows[c[k]] > flows[c[best]]) best = k;
    return best;
  };
  return Search(g, s, t, flows, flow_tolerance, pick);
}

}  // namespace gcs::internal

#include "test_utilities.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>

namespace terrain_io::test {
namespace {

// True iff some edge line of a has all of b on its outer side (up to tol).
bool Separates(const Stone& a, const Stone& b, double tol) {
  for (int i = 0; i < a.num_vertices(); ++i) {
    double min_b = INFINITY;
    for (const Eigen::Vector2d& v : b.vertices()) min_b = std::min(min_b, a.A().row(i).dot(v));
    if (min_b >= a.b()(i) - tol) return true;
  }
  return false;
}

}  // namespace

bool InteriorsOverlap(const Stone& a, const Stone& b, double tol) {
  return !Separates(a, b, tol) && !Separates(b, a, tol);
}

bool SamePolygon(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                 double tol) {
  if (a.size() != b.size() || a.empty()) return false;
  const std::size_t n = a.size();
  for (std::size_t shift = 0; shift < n; ++shift) {
    bool all = true;
    for (std::size_t i = 0; i < n && all; ++i) {
      all = (a[i] - b[(i + shift) % n]).cwiseAbs().maxCoeff() <= tol;
    }
    if (all) return true;
  }
  return false;
}

std::optional<int> PlanOnSamples(const Terrain& terrain, double step, double sprawl,
                                 double spacing) {
  // Sample points: index 0 and 1 are the start feet.
  std::vector<Eigen::Vector2d> points{terrain.start.left, terrain.start.right};
  for (const Stone& stone : terrain.stones) {
    const BoundingBox2d box = stone.BoundingBox();
    for (double x = std::floor(box.min.x() / spacing) * spacing; x <= box.max.x(); x += spacing) {
      for (double y = std::floor(box.min.y() / spacing) * spacing; y <= box.max.y();
           y += spacing) {
        if (stone.Contains(Eigen::Vector2d(x, y), 0.0)) points.emplace_back(x, y);
      }
    }
    for (const Eigen::Vector2d& v : stone.vertices()) {
      points.push_back(v + 1e-6 * (stone.Centroid() - v).normalized());
    }
  }
  const Stone goal("goal", terrain.goal);
  const int n = static_cast<int>(points.size());
  std::vector<std::vector<int>> reachable(n);  // Within one step.
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if ((points[i] - points[j]).cwiseAbs().maxCoeff() <= step) reachable[i].push_back(j);
    }
  }
  auto within_sprawl = [&](int l, int r) {
    return (points[l] - points[r]).cwiseAbs().maxCoeff() <= sprawl;
  };
  // State (left, right, foot that moves next: 0 left, 1 right).
  auto id = [n](int l, int r, int foot) {
    return (static_cast<std::int64_t>(l) * n + r) * 2 + foot;
  };
  std::vector<int> depth(static_cast<std::size_t>(n) * n * 2, -1);
  std::deque<std::int64_t> queue;
  for (int foot = 0; foot < 2; ++foot) {
    depth[id(0, 1, foot)] = 0;
    queue.push_back(id(0, 1, foot));
  }
  while (!queue.empty()) {
    const std::int64_t s = queue.front();
    queue.pop_front();
    const int foot = static_cast<int>(s % 2);
    const int r = static_cast<int>((s / 2) % n);
    const int l = static_cast<int>((s / 2) / n);
    if (goal.Contains(points[l]) && goal.Contains(points[r])) return depth[s];
    const int moving = foot == 0 ? l : r;
    for (const int q : reachable[moving]) {
      const int nl = foot == 0 ? q : l;
      const int nr = foot == 0 ? r : q;
      if (!within_sprawl(nl, nr)) continue;
      const std::int64_t t = id(nl, nr, 1 - foot);
      if (depth[t] >= 0) continue;
      depth[t] = depth[s] + 1;
      queue.push_back(t);
    }
  }
  return std::nullopt;
}

}  // namespace terrain_io::test

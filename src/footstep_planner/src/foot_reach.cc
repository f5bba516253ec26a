#include "foot_reach.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace footstep_planner::internal {
namespace {

using Poly = std::vector<Eigen::Vector2d>;

// The polygon clipped to the half-plane n . p <= c (Sutherland-Hodgman).
Poly ClipHalfPlane(const Poly& in, const Eigen::Vector2d& n, double c) {
  Poly out;
  const size_t k = in.size();
  for (size_t i = 0; i < k; ++i) {
    const Eigen::Vector2d& p = in[i];
    const Eigen::Vector2d& q = in[(i + 1) % k];
    const double fp = n.dot(p) - c, fq = n.dot(q) - c;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out;
}

// The bounding box of the polygon clipped to [lo, hi], or nullopt if they do not meet (a
// tolerance of 1e-9 m towards meeting: the result must contain the exact one).
std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ClipBox(const Poly& poly,
                                                                   const Eigen::Vector2d& lo,
                                                                   const Eigen::Vector2d& hi) {
  constexpr double tol = 1e-9;
  Poly p = poly;
  p = ClipHalfPlane(p, {1, 0}, hi.x() + tol);
  if (p.empty()) return std::nullopt;
  p = ClipHalfPlane(p, {-1, 0}, -(lo.x() - tol));
  if (p.empty()) return std::nullopt;
  p = ClipHalfPlane(p, {0, 1}, hi.y() + tol);
  if (p.empty()) return std::nullopt;
  p = ClipHalfPlane(p, {0, -1}, -(lo.y() - tol));
  if (p.empty()) return std::nullopt;
  Eigen::Vector2d a = p[0], b = p[0];
  for (const auto& v : p) {
    a = a.cwiseMin(v);
    b = b.cwiseMax(v);
  }
  return std::make_pair(Eigen::Vector2d(a.array() - tol), Eigen::Vector2d(b.array() + tol));
}

bool Meets(const Eigen::Vector2d& alo, const Eigen::Vector2d& ahi, const Eigen::Vector2d& blo,
           const Eigen::Vector2d& bhi) {
  return alo.x() <= bhi.x() + 1e-9 && blo.x() <= ahi.x() + 1e-9 && alo.y() <= bhi.y() + 1e-9 &&
         blo.y() <= ahi.y() + 1e-9;
}

bool Inside(const Eigen::Vector2d& alo, const Eigen::Vector2d& ahi, const Eigen::Vector2d& blo,
            const Eigen::Vector2d& bhi) {
  return alo.x() >= blo.x() && alo.y() >= blo.y() && ahi.x() <= bhi.x() && ahi.y() <= bhi.y();
}

}  // namespace

FootReach::FootReach(const terrain_io::Terrain& t, double step, double max_step_up,
                     std::optional<std::chrono::steady_clock::time_point> deadline, int max_boxes,
                     int max_level) {
  const int n = static_cast<int>(t.stones.size());
  auto late = [&] { return deadline && std::chrono::steady_clock::now() > *deadline; };
  history_.resize(n);
  std::vector<Poly> polys(n);
  std::vector<Eigen::Vector2d> blo(n), bhi(n);
  for (int i = 0; i < n; ++i) {
    polys[i] = t.stones[i].vertices();
    const auto b = t.stones[i].BoundingBox();
    blo[i] = b.min;
    bhi[i] = b.max;
  }
  // Which stones a foot on stone j may have come from in one step (j itself included): i with
  // the boxes within the step (a superset of the exact test) and heights within max_step_up.
  // A sweep over the stones sorted by their boxes' lowest x: only those whose x ranges come
  // within the step are compared.
  std::vector<std::vector<int>> from(n);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return blo[a].x() < blo[b].x(); });
  for (int a = 0; a < n; ++a) {
    if ((a & 1023) == 0 && late()) {
      history_.assign(n, {});  // no bound at all: Steps() is 0
      return;
    }
    const int i = order[a];
    for (int b = a; b < n && blo[order[b]].x() <= bhi[i].x() + step + 1e-12; ++b) {
      const int j = order[b];
      if (!Meets(blo[i].array() - step, bhi[i].array() + step, blo[j], bhi[j]) ||
          std::abs(t.stones[i].z() - t.stones[j].z()) > max_step_up + 1e-12)
        continue;
      from[j].push_back(i);
      if (j != i) from[i].push_back(j);
    }
  }
  std::vector<std::vector<Box>> current(n);
  auto grow = [&](int i, Box add) {
    auto& u = current[i];
    for (const Box& b : u)
      if (Inside(add.lo, add.hi, b.lo, b.hi)) return false;
    u.erase(std::remove_if(u.begin(), u.end(), [&](const Box& b) { return Inside(b.lo, b.hi, add.lo, add.hi); }),
            u.end());
    u.push_back(add);
    while (static_cast<int>(u.size()) > max_boxes) {
      size_t bi = 0, bj = 1;
      double best = std::numeric_limits<double>::infinity();
      for (size_t a = 0; a < u.size(); ++a)
        for (size_t c = a + 1; c < u.size(); ++c) {
          const Eigen::Vector2d lo = u[a].lo.cwiseMin(u[c].lo), hi = u[a].hi.cwiseMax(u[c].hi);
          const double area = (hi - lo).prod() - std::max((u[a].hi - u[a].lo).prod(), (u[c].hi - u[c].lo).prod());
          if (area < best) {
            best = area;
            bi = a;
            bj = c;
          }
        }
      Box merged{u[bi].lo.cwiseMin(u[bj].lo), u[bi].hi.cwiseMax(u[bj].hi)};
      u.erase(u.begin() + bj);
      u.erase(u.begin() + bi);
      u.erase(std::remove_if(u.begin(), u.end(), [&](const Box& b) { return Inside(b.lo, b.hi, merged.lo, merged.hi); }),
              u.end());
      u.push_back(merged);
    }
    return true;
  };
  // Level 0: the stones' parts in the goal (the goal's bounding box clips, the polygon test is
  // by its box too: a superset).
  Eigen::Vector2d glo = t.goal[0], ghi = t.goal[0];
  for (const auto& v : t.goal) {
    glo = glo.cwiseMin(v);
    ghi = ghi.cwiseMax(v);
  }
  std::vector<char> changed(n, 0);
  for (int i = 0; i < n; ++i) {
    const auto c = ClipBox(polys[i], glo, ghi);
    if (c && grow(i, {c->first, c->second})) changed[i] = 1;
  }
  for (int k = 0;; ++k) {
    bool any = false;
    for (int i = 0; i < n; ++i) {
      if (!changed[i]) continue;
      any = true;
      history_[i].emplace_back(k, current[i]);
    }
    levels_ = k + 1;
    if (!any) {
      fixpoint_ = true;
      break;
    }
    if (k + 1 > max_level || late()) break;
    // Level k + 1: from every union that changed at level k (its snapshot of level k, not the
    // union growing now), one step back. Unions that did not change were pulled before.
    std::vector<char> next(n, 0);
    for (int j = 0; j < n; ++j) {
      if (!changed[j]) continue;
      const std::vector<Box>& boxes = history_[j].back().second;
      for (const Box& b : boxes) {
        const Eigen::Vector2d lo = b.lo.array() - step, hi = b.hi.array() + step;
        for (int i : from[j]) {
          if (!Meets(blo[i], bhi[i], lo, hi)) continue;
          const auto c = ClipBox(polys[i], lo, hi);
          if (c && grow(i, {c->first, c->second})) next[i] = 1;
        }
      }
    }
    changed = std::move(next);
  }
}

int FootReach::Steps(int stone, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
  if (stone < 0 || stone >= static_cast<int>(history_.size())) return 0;
  for (const auto& [level, u] : history_[stone])
    for (const Box& b : u)
      if (Meets(b.lo, b.hi, lo, hi)) return level;
  return fixpoint_ ? kUnreachable : levels_;
}

}  // namespace footstep_planner::internal

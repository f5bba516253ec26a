#include "convex_polygon.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "terrain_io/stone.h"

namespace terrain_io::internal {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// The intersection of the lines of h1 and h2, or fallback if they are (nearly) parallel.
Eigen::Vector2d IntersectLines(const Halfplane& h1, const Halfplane& h2,
                               const Eigen::Vector2d& fallback) {
  const double det = Cross(h1.n, h2.n);
  if (std::abs(det) < 1e-12) return fallback;
  return Eigen::Vector2d((h1.c * h2.n.y() - h2.c * h1.n.y()) / det,
                         (h1.n.x() * h2.c - h2.n.x() * h1.c) / det);
}

}  // namespace

std::string FormatDouble(double x) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char buffer[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  return buffer;
}

std::string FormatPoint(const Eigen::Vector2d& p) {
  return "(" + FormatDouble(p.x()) + ", " + FormatDouble(p.y()) + ")";
}

double SignedArea(const std::vector<Eigen::Vector2d>& polygon) {
  if (polygon.size() < 3) return 0.0;
  // Relative to vertex 0 for accuracy far from the origin.
  double twice_area = 0.0;
  for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
    twice_area += Cross(polygon[i] - polygon[0], polygon[i + 1] - polygon[0]);
  }
  return 0.5 * twice_area;
}

std::optional<PolygonProblem> CheckConvexPolygon(const std::vector<Eigen::Vector2d>& polygon) {
  const int n = static_cast<int>(polygon.size());
  if (n < 3) {
    return PolygonProblem{
        "polygon has " + std::to_string(n) + " vertices; at least 3 are required", -1};
  }
  for (int i = 0; i < n; ++i) {
    if (!polygon[i].allFinite()) {
      return PolygonProblem{"vertex " + std::to_string(i) + " " + FormatPoint(polygon[i]) +
                                " is not finite",
                            i};
    }
  }
  for (int i = 0; i < n; ++i) {
    if (polygon[i].cwiseAbs().maxCoeff() > Stone::kMaxCoordinate) {
      return PolygonProblem{"vertex " + std::to_string(i) + " " + FormatPoint(polygon[i]) +
                                " is out of range (|coordinate| > " +
                                FormatDouble(Stone::kMaxCoordinate) + " m)",
                            i};
    }
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if ((polygon[j] - polygon[i]).norm() < Stone::kMinEdgeLength) {
      return PolygonProblem{"vertices " + std::to_string(i) + " and " + std::to_string(j) +
                                " coincide at " + FormatPoint(polygon[i]) +
                                " (duplicate consecutive vertices)",
                            j};
    }
  }
  const double area = SignedArea(polygon);
  if (!(std::abs(area) >= Stone::kMinArea)) {
    return PolygonProblem{"polygon is degenerate: its area " + FormatDouble(std::abs(area)) +
                              " is below " + FormatDouble(Stone::kMinArea),
                          -1};
  }
  const double orientation = area > 0 ? 1.0 : -1.0;
  double total_turn = 0.0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d e_in = polygon[i] - polygon[(i + n - 1) % n];
    const Eigen::Vector2d e_out = polygon[(i + 1) % n] - polygon[i];
    const double cross = orientation * Cross(e_in, e_out);
    const double dot = e_in.dot(e_out);
    const double sine = cross / (e_in.norm() * e_out.norm());
    const std::string where = "vertex " + std::to_string(i) + " " + FormatPoint(polygon[i]);
    if (std::abs(sine) <= Stone::kCollinearSin) {
      if (dot > 0) {
        return PolygonProblem{
            "polygon is degenerate: " + where +
                " is collinear with its neighbours (collinear vertices are rejected)",
            i};
      }
      return PolygonProblem{"polygon is degenerate: it folds back on itself at " + where, i};
    }
    if (cross < 0) return PolygonProblem{"polygon is not convex: reflex " + where, i};
    total_turn += std::atan2(cross, dot);
  }
  if (std::abs(total_turn - kTwoPi) > 1e-6) {
    return PolygonProblem{"polygon is not simple: its boundary winds " +
                              std::to_string(static_cast<int>(std::lround(total_turn / kTwoPi))) +
                              " times around its interior",
                          -1};
  }
  return std::nullopt;
}

void MakeCounterClockwise(std::vector<Eigen::Vector2d>* polygon) {
  if (SignedArea(*polygon) < 0) std::reverse(polygon->begin() + 1, polygon->end());
}

std::vector<Eigen::Vector2d> IntersectHalfplanes(const std::vector<Halfplane>& halfplanes,
                                                 const std::vector<Eigen::Vector2d>& initial,
                                                 double min_edge, double collinear_sin,
                                                 bool* touches_initial) {
  if (touches_initial != nullptr) *touches_initial = false;
  // All lines: the given half-planes, then the edges of the initial polygon.
  std::vector<Halfplane> lines = halfplanes;
  const int num_given = static_cast<int>(halfplanes.size());
  const int n0 = static_cast<int>(initial.size());
  // The polygon: points[j] starts edge j, which lies on lines[labels[j]].
  std::vector<Eigen::Vector2d> points = initial;
  std::vector<int> labels(n0);
  for (int i = 0; i < n0; ++i) {
    const Eigen::Vector2d d = initial[(i + 1) % n0] - initial[i];
    const Eigen::Vector2d normal = Eigen::Vector2d(d.y(), -d.x()).normalized();
    lines.push_back(Halfplane{normal, normal.dot(initial[i])});
    labels[i] = num_given + i;
  }

  // Sutherland-Hodgman clipping of a convex polygon, one half-plane at a time, tracking labels.
  for (int h = 0; h < num_given && points.size() >= 3; ++h) {
    const Halfplane& clip = halfplanes[h];
    std::vector<Eigen::Vector2d> out_points;
    std::vector<int> out_labels;
    const std::size_t m = points.size();
    for (std::size_t j = 0; j < m; ++j) {
      const Eigen::Vector2d& cur = points[j];
      const Eigen::Vector2d& nxt = points[(j + 1) % m];
      const double s_cur = clip.n.dot(cur) - clip.c;
      const double s_nxt = clip.n.dot(nxt) - clip.c;
      const bool cur_in = s_cur <= 0;
      const bool nxt_in = s_nxt <= 0;
      if (cur_in) {
        out_points.push_back(cur);
        out_labels.push_back(labels[j]);
        if (!nxt_in) {
          out_points.push_back(cur + (s_cur / (s_cur - s_nxt)) * (nxt - cur));
          out_labels.push_back(h);
        }
      } else if (nxt_in) {
        out_points.push_back(cur + (s_cur / (s_cur - s_nxt)) * (nxt - cur));
        out_labels.push_back(labels[j]);
      }
    }
    points = std::move(out_points);
    labels = std::move(out_labels);
  }
  if (points.size() < 3) return {};

  // Recompute every vertex from its two lines and drop redundant lines until none is left.
  std::vector<Eigen::Vector2d> vertices;
  auto compute_vertices = [&]() {
    const std::size_t k = labels.size();
    vertices.resize(k);
    for (std::size_t i = 0; i < k; ++i) {
      vertices[i] = IntersectLines(lines[labels[(i + k - 1) % k]], lines[labels[i]], points[i]);
    }
  };
  // Drops edge i: vertices i and i + 1 merge.
  auto erase_edge = [&](std::size_t i) {
    const std::size_t k = labels.size();
    const std::size_t next = (i + 1) % k;
    points[next] = 0.5 * (vertices[i] + vertices[next]);
    points.erase(points.begin() + static_cast<std::ptrdiff_t>(i));
    labels.erase(labels.begin() + static_cast<std::ptrdiff_t>(i));
  };
  bool changed = true;
  while (changed && labels.size() >= 3) {
    changed = false;
    compute_vertices();
    const std::size_t k = labels.size();
    for (std::size_t i = 0; i < k && !changed; ++i) {
      if ((vertices[(i + 1) % k] - vertices[i]).norm() < min_edge) {
        erase_edge(i);
        changed = true;
      }
    }
    for (std::size_t i = 0; i < k && !changed; ++i) {
      const std::size_t prev = (i + k - 1) % k;
      const Eigen::Vector2d e_in = vertices[i] - vertices[prev];
      const Eigen::Vector2d e_out = vertices[(i + 1) % k] - vertices[i];
      if (std::abs(Cross(e_in, e_out)) <= collinear_sin * e_in.norm() * e_out.norm()) {
        erase_edge(e_in.norm() < e_out.norm() ? prev : i);
        changed = true;
      }
    }
  }
  if (labels.size() < 3) return {};
  compute_vertices();
  if (touches_initial != nullptr) {
    *touches_initial = std::any_of(labels.begin(), labels.end(),
                                   [num_given](int label) { return label >= num_given; });
  }
  return vertices;
}

}  // namespace terrain_io::internal

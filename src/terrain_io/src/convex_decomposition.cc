#include "terrain_io/convex_decomposition.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

// Boost 1.74's overlay rescales coordinates to integers (its default "robustness" policy): cut
// parts may differ from the input by ~1e-7 relative, but degenerate cuts (through vertices,
// along edges) are handled; without it, such cuts lose parts.
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>

#include "convex_polygon.h"
#include "option_check.h"

namespace terrain_io {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, /*ClockWise=*/false, /*Closed=*/true>;
using BMulti = bg::model::multi_polygon<BPolygon>;
using BRing = bg::model::ring<BPoint, false, true>;

Eigen::Vector2d ToEigen(const BPoint& p) { return Eigen::Vector2d(p.x(), p.y()); }

using internal::Cross;

BRing ToRing(const std::vector<Eigen::Vector2d>& points) {
  BRing ring;
  for (const Eigen::Vector2d& p : points) ring.push_back(BPoint(p.x(), p.y()));
  if (!points.empty()) ring.push_back(ring.front());
  return ring;
}

// The open vertex list of a closed ring.
std::vector<Eigen::Vector2d> OpenRing(const BRing& ring) {
  std::vector<Eigen::Vector2d> out;
  for (std::size_t i = 0; i + 1 < ring.size(); ++i) out.push_back(ToEigen(ring[i]));
  return out;
}

// Removes duplicate and (nearly) collinear vertices of a convex CCW polygon.
std::vector<Eigen::Vector2d> CleanConvex(std::vector<Eigen::Vector2d> v) {
  bool changed = true;
  while (changed && v.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < v.size() && v.size() >= 3; ++i) {
      const Eigen::Vector2d& a = v[(i + v.size() - 1) % v.size()];
      const Eigen::Vector2d& b = v[i];
      const Eigen::Vector2d& c = v[(i + 1) % v.size()];
      const double ab = (b - a).norm(), bc = (c - b).norm();
      if (ab < 1e-9 || bc < 1e-9 || Cross(b - a, c - b) <= 1e-7 * ab * bc) {
        v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  return v;
}

// The pockets of a hole-free part: its convex hull and, for each hull edge that bridges a chain
// of boundary vertices, the largest distance of a chain vertex inside the bridge's line.
struct Concavity {
  std::vector<Eigen::Vector2d> hull;  // CCW, open.
  double depth{0.0};
  Eigen::Vector2d deepest{Eigen::Vector2d::Zero()};  // The deepest vertex.
  Eigen::Vector2d before{Eigen::Vector2d::Zero()};   // Its neighbours on the boundary.
  Eigen::Vector2d after{Eigen::Vector2d::Zero()};
  Eigen::Vector2d bridge{Eigen::Vector2d::UnitX()};  // Direction of the bridging hull edge.
};

Concavity AnalyzeConcavity(const BPolygon& part) {
  Concavity out;
  const std::vector<Eigen::Vector2d> pts = OpenRing(part.outer());
  BRing hull_ring;
  bg::convex_hull(part.outer(), hull_ring);
  out.hull = OpenRing(hull_ring);
  if (pts.size() < 3 || out.hull.size() < 3) return out;
  // Hull vertices are copies of boundary vertices: find their positions on the boundary.
  std::map<std::pair<double, double>, std::size_t> position;
  for (std::size_t i = 0; i < pts.size(); ++i) position.emplace(std::make_pair(pts[i].x(), pts[i].y()), i);
  std::vector<std::size_t> at;
  for (const Eigen::Vector2d& h : out.hull) {
    const auto it = position.find(std::make_pair(h.x(), h.y()));
    if (it != position.end()) at.push_back(it->second);
  }
  const std::size_t n = pts.size();
  for (std::size_t k = 0; k < at.size(); ++k) {
    const std::size_t i = at[k], j = at[(k + 1) % at.size()];
    const Eigen::Vector2d a = pts[i], b = pts[j];
    const Eigen::Vector2d d = b - a;
    const double length = d.norm();
    if (length <= 0) continue;
    for (std::size_t m = (i + 1) % n; m != j; m = (m + 1) % n) {
      const double depth = Cross(d, pts[m] - a) / length;
      if (depth > out.depth) {
        out.depth = depth;
        out.deepest = pts[m];
        out.before = pts[(m + n - 1) % n];
        out.after = pts[(m + 1) % n];
        out.bridge = d / length;
      }
    }
  }
  return out;
}

// The parts of `part` on either side of the line through p with direction d.
std::vector<BPolygon> SplitByLine(const BPolygon& part, const Eigen::Vector2d& p,
                                  const Eigen::Vector2d& direction) {
  bg::model::box<BPoint> box;
  bg::envelope(part, box);
  const double r = 4.0 * (std::abs(box.max_corner().x() - box.min_corner().x()) +
                          std::abs(box.max_corner().y() - box.min_corner().y()) +
                          (p - ToEigen(box.min_corner())).norm() + 1.0);
  const Eigen::Vector2d d = direction.normalized();
  const Eigen::Vector2d n(-d.y(), d.x());
  std::vector<BPolygon> out;
  for (const double side : {1.0, -1.0}) {
    const Eigen::Vector2d m = side * n;
    // CCW half-plane box on the side m of the line.
    std::vector<Eigen::Vector2d> corners = {p - r * d, p + r * d, p + r * d + r * m,
                                            p - r * d + r * m};
    if (side < 0) std::reverse(corners.begin(), corners.end());
    BPolygon half;
    half.outer() = ToRing(corners);
    bg::correct(half);
    BMulti result;
    bg::intersection(part, half, result);
    for (BPolygon& piece : result) {
      if (bg::area(piece) > 1e-12) out.push_back(std::move(piece));
    }
  }
  return out;
}

struct Part {
  BPolygon polygon;
  Concavity concavity;  // Valid for hole-free parts.
  double area{0.0};
};


}  // namespace

ConvexDecomposition DecomposeConvex(const PolygonWithHoles& polygon,
                                    const ConvexDecompositionOptions& options) {
  const internal::OptionCheck Require("ConvexDecompositionOptions");
  Require(std::isfinite(options.concavity_tolerance) && options.concavity_tolerance >= 0,
          "concavity_tolerance = " + internal::FormatDouble(options.concavity_tolerance) +
              " must be finite and >= 0");
  Require(std::isfinite(options.min_part_area) && options.min_part_area >= 0,
          "min_part_area = " + internal::FormatDouble(options.min_part_area) +
              " must be finite and >= 0");
  Require(options.max_parts >= 1, "max_parts = " + std::to_string(options.max_parts) +
                                      " must be >= 1");
  auto finite = [](const std::vector<Eigen::Vector2d>& ring) {
    return std::all_of(ring.begin(), ring.end(),
                       [](const Eigen::Vector2d& p) { return p.allFinite(); });
  };
  if (!finite(polygon.outer) ||
      !std::all_of(polygon.holes.begin(), polygon.holes.end(), finite)) {
    throw std::invalid_argument("DecomposeConvex: a coordinate is not finite");
  }
  ConvexDecomposition out;
  if (polygon.outer.size() < 3) return out;

  BPolygon input;
  input.outer() = ToRing(polygon.outer);
  for (const auto& hole : polygon.holes) {
    if (hole.size() >= 3) input.inners().push_back(ToRing(hole));
  }
  bg::correct(input);

  const double tol = options.concavity_tolerance;
  std::deque<BPolygon> todo{input};
  std::vector<Part> done;
  // Parts still to be looked at plus parts done never exceed max_parts; beyond, parts are final.
  auto at_limit = [&]() {
    return static_cast<int>(todo.size() + done.size()) + 1 > options.max_parts;
  };
  while (!todo.empty()) {
    BPolygon part = std::move(todo.front());
    todo.pop_front();
    const double area = bg::area(part);
    if (area <= options.min_part_area || area <= 1e-12) {
      ++out.parts_dropped;
      continue;
    }
    if (!part.inners().empty()) {
      if (at_limit()) {
        out.part_limit_reached = true;
        ++out.parts_dropped;
        continue;
      }
      // Cut through the centroid of the largest hole, across the part's longer side.
      std::size_t largest = 0;
      double largest_area = 0;
      for (std::size_t h = 0; h < part.inners().size(); ++h) {
        const double a = std::abs(bg::area(part.inners()[h]));
        if (a > largest_area) {
          largest_area = a;
          largest = h;
        }
      }
      BPolygon hole;
      hole.outer() = part.inners()[largest];
      bg::correct(hole);
      BPoint c(0.0, 0.0);
      bg::centroid(hole, c);
      bg::model::box<BPoint> box;
      bg::envelope(part, box);
      const bool wide = box.max_corner().x() - box.min_corner().x() >=
                        box.max_corner().y() - box.min_corner().y();
      const Eigen::Vector2d direction = wide ? Eigen::Vector2d::UnitY() : Eigen::Vector2d::UnitX();
      std::vector<BPolygon> pieces = SplitByLine(part, ToEigen(c), direction);
      ++out.cuts;
      for (BPolygon& p : pieces) todo.push_back(std::move(p));
      continue;
    }
    Part result{part, AnalyzeConcavity(part), area};
    if (result.concavity.depth <= tol || at_limit()) {
      if (result.concavity.depth > tol) out.part_limit_reached = true;
      done.push_back(std::move(result));
      continue;
    }
    // Cut through the deepest pocket vertex: along either of its edges, or across the pocket.
    const Concavity& cv = result.concavity;
    const Eigen::Vector2d candidates[3] = {cv.deepest - cv.before, cv.after - cv.deepest,
                                           Eigen::Vector2d(-cv.bridge.y(), cv.bridge.x())};
    std::vector<BPolygon> best;
    double best_score = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& d : candidates) {
      if (d.norm() <= 0) continue;
      std::vector<BPolygon> pieces = SplitByLine(part, cv.deepest, d);
      if (pieces.size() < 2) continue;
      double worst = 0;
      for (const BPolygon& p : pieces) {
        worst = std::max(worst, p.inners().empty() ? AnalyzeConcavity(p).depth
                                                   : std::numeric_limits<double>::max());
      }
      // Prefer cuts that leave shallow parts, then few parts.
      const double score = worst + 1e-6 * static_cast<double>(pieces.size());
      if (score < best_score) {
        best_score = score;
        best = std::move(pieces);
      }
    }
    if (best.empty()) {
      done.push_back(std::move(result));  // Cannot cut (degenerate): keep it, conservatively.
      continue;
    }
    ++out.cuts;
    for (BPolygon& p : best) todo.push_back(std::move(p));
  }

  // Merge neighbouring parts whose union is hole-free and within the tolerance.
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < done.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < done.size() && !merged; ++j) {
        if (done[i].concavity.depth > tol || done[j].concavity.depth > tol) continue;
        if (!bg::intersects(done[i].polygon, done[j].polygon)) continue;
        BMulti u;
        bg::union_(done[i].polygon, done[j].polygon, u);
        if (u.size() != 1 || !u[0].inners().empty()) continue;
        Concavity c = AnalyzeConcavity(u[0]);
        if (c.depth > tol) continue;
        done[i] = Part{u[0], std::move(c), done[i].area + done[j].area};
        done.erase(done.begin() + static_cast<std::ptrdiff_t>(j));
        ++out.merges;
        merged = true;
      }
    }
  }

  for (Part& part : done) {
    std::vector<Eigen::Vector2d> hull = CleanConvex(part.concavity.hull);
    if (hull.size() < 3 || internal::SignedArea(hull) <= 1e-12) {
      ++out.parts_dropped;
      continue;
    }
    out.pieces.push_back(ConvexPiece{std::move(hull), part.concavity.depth, part.area});
  }
  return out;
}

}  // namespace terrain_io

#include "geometry_test_utilities.h"

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

namespace terrain_io::test {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
using BPolygon = bg::model::polygon<BPoint, false, true>;
using BMulti = bg::model::multi_polygon<BPolygon>;

template <class Ring>
void Fill(Ring* ring, const std::vector<Eigen::Vector2d>& points) {
  for (const Eigen::Vector2d& p : points) ring->push_back(BPoint(p.x(), p.y()));
  if (!points.empty()) ring->push_back(ring->front());
}

BPolygon ToBoost(const PolygonWithHoles& p) {
  BPolygon out;
  Fill(&out.outer(), p.outer);
  for (const auto& hole : p.holes) {
    out.inners().emplace_back();
    Fill(&out.inners().back(), hole);
  }
  bg::correct(out);
  return out;
}

BMulti Union(const std::vector<std::vector<Eigen::Vector2d>>& polygons) {
  BMulti u;
  for (const auto& points : polygons) {
    BPolygon p;
    Fill(&p.outer(), points);
    bg::correct(p);
    BMulti next;
    bg::union_(u, p, next);
    u = std::move(next);
  }
  return u;
}

}  // namespace

double UnionArea(const std::vector<std::vector<Eigen::Vector2d>>& polygons) {
  return bg::area(Union(polygons));
}

double IntersectionArea(const std::vector<std::vector<Eigen::Vector2d>>& polygons,
                        const PolygonWithHoles& region) {
  BMulti result;
  bg::intersection(Union(polygons), ToBoost(region), result);
  return bg::area(result);
}

bool InPolygon(const PolygonWithHoles& polygon, const Eigen::Vector2d& p, double tol) {
  const BPolygon b = ToBoost(polygon);
  const BPoint q(p.x(), p.y());
  return bg::covered_by(q, b) || bg::distance(q, b) <= tol;
}

PolygonWithHoles FromStone(const Stone& stone) { return PolygonWithHoles{stone.vertices(), {}}; }

}  // namespace terrain_io::test

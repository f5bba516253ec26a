#pragma once

// Boost.Geometry helpers for tests: areas of unions and intersections of polygons.

#include <vector>

#include <Eigen/Core>

#include "terrain_io/polygon_with_holes.h"
#include "terrain_io/stone.h"

namespace terrain_io::test {

/// Area of the union of convex polygons (CCW vertex lists), m^2.
[[nodiscard]] double UnionArea(const std::vector<std::vector<Eigen::Vector2d>>& polygons);

/// Area of (union of polygons) intersected with region, m^2.
[[nodiscard]] double IntersectionArea(const std::vector<std::vector<Eigen::Vector2d>>& polygons,
                                      const PolygonWithHoles& region);

/// True iff p is in the closed polygon with holes grown by tol.
[[nodiscard]] bool InPolygon(const PolygonWithHoles& polygon, const Eigen::Vector2d& p,
                             double tol = 1e-9);

/// A polygon with holes from a convex stone (no holes).
[[nodiscard]] PolygonWithHoles FromStone(const Stone& stone);

}  // namespace terrain_io::test

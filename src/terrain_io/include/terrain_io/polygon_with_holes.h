#pragma once

#include <vector>

#include <Eigen/Core>

namespace terrain_io {

/// A polygon with holes in the plane (OGC simple-features rules): the outer ring is
/// counter-clockwise, every hole is clockwise and inside the outer ring, rings are simple and may
/// touch each other only at single points. Rings are open: the first vertex is not repeated.
struct PolygonWithHoles {
  std::vector<Eigen::Vector2d> outer;
  std::vector<std::vector<Eigen::Vector2d>> holes;
};

/// The area of the outer ring minus the areas of the holes, m^2 (>= 0 for valid polygons).
[[nodiscard]] double Area(const PolygonWithHoles& polygon);

}  // namespace terrain_io

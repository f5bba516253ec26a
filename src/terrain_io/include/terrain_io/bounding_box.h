#pragma once

#include <Eigen/Core>

namespace terrain_io {

/// An axis-aligned box in the plane, {p : min <= p <= max} componentwise.
/// A default-constructed box is the degenerate box at the origin.
struct BoundingBox2d {
  Eigen::Vector2d min{Eigen::Vector2d::Zero()};
  Eigen::Vector2d max{Eigen::Vector2d::Zero()};

  /// The extent max - min.
  [[nodiscard]] Eigen::Vector2d size() const { return max - min; }
};

}  // namespace terrain_io

#pragma once

// Internal helpers shared by Stone, the terrain file reader and the generators. Not installed.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace terrain_io::internal {

inline constexpr double kPi = 3.14159265358979323846;

/// The z component of the cross product a x b (positive if b is CCW of a).
[[nodiscard]] inline double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// Why a polygon is not an acceptable convex polygon; vertex is the offending input index or -1.
struct PolygonProblem {
  std::string message;
  int vertex{-1};
};

/// The signed area (shoelace), positive for CCW order.
[[nodiscard]] double SignedArea(const std::vector<Eigen::Vector2d>& polygon);

/// Checks the Stone invariants (see stone.h) on polygon in either orientation.
/// @returns std::nullopt if the polygon is acceptable.
[[nodiscard]] std::optional<PolygonProblem> CheckConvexPolygon(
    const std::vector<Eigen::Vector2d>& polygon);

/// Reverses a CW polygon in place (keeping vertex 0 first); CCW polygons are left alone.
void MakeCounterClockwise(std::vector<Eigen::Vector2d>* polygon);

/// The half-plane {p : n.p <= c}.
struct Halfplane {
  Eigen::Vector2d n;
  double c;
};

/// Intersects the convex CCW polygon `initial` with the half-planes and returns the vertices (CCW)
/// of the result, each recomputed as the intersection of its two edge lines. Edges shorter than
/// min_edge and vertices with |sin(turn)| <= collinear_sin are removed by dropping the redundant
/// line. The result may have fewer than 3 vertices (empty). *touches_initial (if not null) tells
/// whether an edge of `initial` survives in the result.
[[nodiscard]] std::vector<Eigen::Vector2d> IntersectHalfplanes(
    const std::vector<Halfplane>& halfplanes, const std::vector<Eigen::Vector2d>& initial,
    double min_edge, double collinear_sin, bool* touches_initial);

/// "(x, y)" with round-trip precision, for messages.
[[nodiscard]] std::string FormatPoint(const Eigen::Vector2d& p);
[[nodiscard]] std::string FormatDouble(double x);

}  // namespace terrain_io::internal

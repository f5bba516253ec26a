#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "terrain_io/bounding_box.h"

namespace terrain_io {

/// A stepping stone: a convex polygon in the plane at height z.
///
/// The stone is stored in both representations:
///  - V-representation: vertices() in counter-clockwise (CCW) order;
///  - H-representation: {p : A() p <= b()}, one row per edge, every row of A() of unit norm, so
///    b_i - A_i p is the Euclidean distance from p to the line of edge i (positive inside).
///    Row i belongs to the edge from vertices()[i] to vertices()[(i + 1) % k].
///
/// Invariants (checked once, in the constructor): at least 3 vertices, all coordinates and z
/// finite (|coordinate| <= kMaxCoordinate), strictly convex, simple (winds exactly once), area >= kMinArea.
///
/// Collinear vertices are *rejected*, not removed: a vertex whose two edges turn by less than
/// kCollinearSin (sine of the turning angle) is an error. This keeps vertices() equal to the
/// input up to orientation, so files round-trip unchanged. Duplicate consecutive vertices (an edge
/// shorter than kMinEdgeLength) are rejected too.
///
/// Stones are cheap value types: copyable and movable.
class Stone final {
 public:
  /// Smallest accepted area, m^2.
  static constexpr double kMinArea = 1e-9;
  /// Smallest accepted edge length, m (shorter edges count as duplicate vertices).
  static constexpr double kMinEdgeLength = 1e-9;
  /// A vertex whose edges turn by an angle with |sin| at most this is collinear.
  static constexpr double kCollinearSin = 1e-9;
  /// Largest accepted |coordinate|, m (keeps every derived quantity finite).
  static constexpr double kMaxCoordinate = 1e9;

  /// Builds a stone from a polygon given in CW or CCW order; it is stored CCW, starting at the
  /// same first vertex.
  /// @throws std::invalid_argument if the polygon has fewer than 3 vertices, a non-finite or
  ///   out-of-range coordinate, duplicate consecutive or collinear vertices, is not convex, self-intersects,
  ///   has area below kMinArea, or if z is not finite. The message names the stone and the vertex.
  Stone(std::string name, std::vector<Eigen::Vector2d> polygon, double z = 0.0);

  Stone(const Stone&) = default;
  Stone& operator=(const Stone&) = default;
  Stone(Stone&&) = default;
  Stone& operator=(Stone&&) = default;
  ~Stone() = default;

  [[nodiscard]] const std::string& name() const { return name_; }
  /// The vertices in CCW order.
  [[nodiscard]] const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  /// Number of vertices (= number of edges = rows of A()).
  [[nodiscard]] int num_vertices() const { return static_cast<int>(vertices_.size()); }
  [[nodiscard]] double z() const { return z_; }
  /// k x 2, unit-norm rows (outward edge normals).
  [[nodiscard]] const Eigen::MatrixXd& A() const { return A_; }
  /// k offsets: b_i = A_i v_i for the edge starting at vertex i.
  [[nodiscard]] const Eigen::VectorXd& b() const { return b_; }

  /// Area, m^2 (> 0).
  [[nodiscard]] double Area() const { return area_; }
  /// The area centroid (strictly inside).
  [[nodiscard]] Eigen::Vector2d Centroid() const { return centroid_; }
  /// The smallest axis-aligned box containing the stone.
  [[nodiscard]] BoundingBox2d BoundingBox() const;

  /// True iff p is in the stone grown by tol: A p <= b + tol (tol is a distance, since the rows
  /// of A have unit norm). A negative tol asks for points at least |tol| inside.
  [[nodiscard]] bool Contains(const Eigen::Vector2d& p, double tol = 1e-9) const;

  /// Largest signed distance from p to the lines of the edges: max_i (A_i p - b_i). It is <= 0
  /// exactly for points of the stone; for those, -MaxViolation(p) is the distance to the boundary.
  [[nodiscard]] double MaxViolation(const Eigen::Vector2d& p) const;

  /// The inward offset of the stone by margin (the conservative terrain of the paper): every
  /// half-plane A_i p <= b_i is moved to A_i p <= b_i - margin, and the vertices are recomputed as
  /// intersections of the surviving lines (edges that become redundant are dropped, edges that
  /// become shorter than kMinEdgeLength are dropped). Name and z are kept.
  /// @returns std::nullopt if nothing of area >= kMinArea is left.
  /// @throws std::invalid_argument if margin is negative or not finite.
  [[nodiscard]] std::optional<Stone> Shrunk(double margin) const;

 private:
  std::string name_;
  std::vector<Eigen::Vector2d> vertices_;
  double z_{0.0};
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
  double area_{0.0};
  Eigen::Vector2d centroid_{Eigen::Vector2d::Zero()};
};

/// The stone {p : A p <= b} (rows need not be normalised; zero rows are rejected), i.e. the
/// V-representation of a bounded intersection of half-planes. Redundant half-planes are dropped.
/// @throws std::invalid_argument if A is not k x 2 with k == b.size(), an entry is not finite, a
///   row is zero, or the intersection is unbounded or has area below Stone::kMinArea.
[[nodiscard]] Stone StoneFromHalfplanes(std::string name, const Eigen::MatrixXd& A,
                                        const Eigen::VectorXd& b, double z = 0.0);

}  // namespace terrain_io

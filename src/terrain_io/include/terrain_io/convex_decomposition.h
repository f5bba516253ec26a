#pragma once

#include <vector>

#include <Eigen/Core>

#include "terrain_io/polygon_with_holes.h"

namespace terrain_io {

/// Options of DecomposeConvex(). Lengths in m, areas in m^2.
struct ConvexDecompositionOptions {
  /// A part whose pockets (the regions between its boundary and its convex hull) are at most
  /// this deep is not cut further: its convex hull is taken. This absorbs the staircase of a
  /// straight edge seen through a grid (up to about one cell deep) without cutting every step.
  /// >= 0. Default 0.03 (1.5 cells of a 2 cm map).
  double concavity_tolerance = 0.03;
  /// Parts with less area are dropped. >= 0. Default 0.
  double min_part_area = 0.0;
  /// Once there are this many parts, no part is cut any more (one cut can still make several
  /// parts): a part's hull is used with its (larger) concavity, and a part that still has holes
  /// is dropped. >= 1. Default 1024.
  int max_parts = 1024;
};

/// One convex piece: the convex hull of a part of the input polygon.
struct ConvexPiece {
  /// CCW, strictly convex (collinear and duplicate points removed), >= 3 vertices.
  std::vector<Eigen::Vector2d> vertices;
  /// The depth of the part's deepest pocket, m: every point of the piece that is at least this
  /// far inside the piece's boundary belongs to the input polygon (so the piece shrunk by it lies
  /// in the input). 0 if the part is convex.
  double concavity{0.0};
  /// Area of the part of the input polygon it stands for, m^2 (<= the area of the piece).
  double part_area{0.0};
};

/// The result of DecomposeConvex().
struct ConvexDecomposition {
  std::vector<ConvexPiece> pieces;
  /// Straight cuts made, and pairs of neighbouring parts merged back afterwards (a cut made for
  /// one pocket often splits parts that together are convex enough).
  int cuts{0};
  int merges{0};
  /// Parts dropped for their size or for the part limit.
  int parts_dropped{0};
  bool part_limit_reached{false};
};

/// Approximate convex decomposition of a polygon with holes, with Boost.Geometry for the
/// polygon operations (hull, intersection, union, validity):
///  1. a part with holes is cut by a straight line through its largest hole (across its longer
///     side), until no part has a hole;
///  2. a part whose deepest pocket exceeds concavity_tolerance is cut by a line through the
///     pocket's deepest vertex, along one of its edges or across the pocket (whichever leaves
///     the shallowest parts), until every part is within the tolerance;
///  3. neighbouring parts whose union is hole-free and within the tolerance are merged;
///  4. every part becomes its convex hull (a ConvexPiece with its concavity).
/// The parts partition the input, so the pieces cover it; pieces of neighbouring parts may
/// overlap by at most their concavity. Deterministic. Boost.Geometry's overlay may move cut
/// points by about 1e-7 of the polygon's size, so these statements hold to that precision.
/// @throws std::invalid_argument if an option is out of range or a coordinate is not finite.
[[nodiscard]] ConvexDecomposition DecomposeConvex(const PolygonWithHoles& polygon,
                                                  const ConvexDecompositionOptions& options = {});

}  // namespace terrain_io

#pragma once

#include <cstdint>

#include "terrain_io/terrain.h"

namespace terrain_io {

/// Options of GenerateGridTerrain(). Lengths in m, angles in degrees.
///
/// Stone (c, r) (column c = 0..cols-1 along +x, row r = 0..rows-1 along +y) sits in a square cell
/// of side stone_size centred at (c * pitch, (r - (rows - 1) / 2) * pitch), pitch = stone_size +
/// gap. The stone is a square rotated by a random angle and scaled so that its axis-aligned
/// footprint fits the cell: side = stone_size * (1 - size_jitter * u) / (|cos a| + |sin a|).
/// Hence stones never overlap (for any rotation) and, for gap > 0, never touch.
struct GridTerrainOptions {
  /// Number of rows (along y), >= 1. Default 3.
  int rows = 3;
  /// Number of columns (along x, the direction of travel), >= 2. Default 6.
  int cols = 6;
  /// Side of a cell, i.e. of an unrotated, unjittered stone; > 0. Default 0.4 m.
  double stone_size = 0.4;
  /// Gap between neighbouring cells, >= 0. Default 0.15 m.
  double gap = 0.15;
  /// Each stone is rotated by a uniform angle in [-max_rotation_deg, max_rotation_deg];
  /// in [0, 90]. Default 0 (axis-aligned squares).
  double max_rotation_deg = 0.0;
  /// Each stone's side is scaled by a uniform factor in (1 - size_jitter, 1]; in [0, 1).
  /// Default 0 (all stones the same size).
  double size_jitter = 0.0;
  /// Probability that a stone of an inner column (not the first or last) is left out; in [0, 1].
  /// The first column (start) and the last column (goal) are always complete. Default 0.
  double missing_probability = 0.0;
  /// Seed of the std::mt19937_64 stream; the same options always give the same terrain, on every
  /// platform. Default 0.
  std::uint64_t seed = 0;
  /// Every stone is replaced by Stone::Shrunk(shrink) (the conservative terrain); stones that
  /// vanish are dropped. >= 0. Default 0 (no shrinking).
  double shrink = 0.0;
  /// 2.5-D terrains: every stone's z is uniform in [0, max_height], drawn from a stream of its
  /// own (seeded with `seed`), so the stones' outlines do not depend on max_height. >= 0.
  /// Default 0 (all stones at z = 0).
  double max_height = 0.0;
};

/// A seeded random field of stones on a grid along +x (see GridTerrainOptions). Stones are named
/// "s0", "s1", ... column by column (from -y to +y within a column), consecutively after
/// dropping missing or vanished stones. Both start feet are on the (shrunk) middle stone of column
/// 0 (row rows / 2), the left foot at larger y, symmetric about its centroid; the goal polygon is
/// the rectangle covering the last column's cells and their half gaps.
/// @throws std::invalid_argument if an option is out of range, or if shrink removes the start
///   stone.
[[nodiscard]] Terrain GenerateGridTerrain(const GridTerrainOptions& options);

/// Checks GridTerrainOptions without generating anything.
/// @throws std::invalid_argument naming the first option that is out of range.
void CheckGridTerrainOptions(const GridTerrainOptions& options);

/// The adversarial symmetric terrain (the paper's Fig. 10a): a start stone and a goal stone on
/// the x axis, joined only by two mirror-image branches of three stones each, one at y > 0 and
/// one at y < 0, with nothing in between. The terrain, start feet and goal are exactly symmetric
/// under y -> -y (the left foot mirrors to the right foot), so a planner's convex relaxation has
/// no reason to prefer either branch. Plannable with step 0.4 m and sprawl 0.5 m.
[[nodiscard]] Terrain SymmetricTerrain();

/// The built-in demo terrain (like the paper's Fig. 1): 15 irregular convex stones between a
/// start box at the left (x in [0, 0.6]) and a goal box at the right (x in [3.4, 4.0]), with gaps
/// of 0.1-0.3 m, several routes, and dead ends. Plannable with step 0.4 m (|dx|, |dy| of the
/// swing foot per step) and sprawl 0.5 m (|x_l - x_r|, |y_l - y_r| after every step).
[[nodiscard]] Terrain DefaultTerrain();

}  // namespace terrain_io

#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace terrain_io {

/// What a height-map cell knows about its (x, y) column.
enum class CellState : std::uint8_t {
  /// Nothing is known: no voxel of the map covers the column.
  kUnknown = 0,
  /// Only free voxels cover the column: looked at, and there is nothing to stand on (a gap).
  kFree = 1,
  /// At least one occupied voxel: height() is the top face of the highest one.
  kSurface = 2,
};

/// A 2.5-D height map on a regular grid of square cells (the top surface of a voxel map).
///
/// Cell (ix, iy), 0 <= ix < nx, 0 <= iy < ny, covers [origin.x + ix * resolution, + resolution) x
/// [origin.y + iy * resolution, + resolution). Cells are stored row by row: index = iy * nx + ix.
///
/// Invariants (checked by CheckHeightMap()): resolution finite and > 0, origin finite, nx, ny >= 0,
/// state and height of size nx * ny, height finite exactly where state is kSurface (NaN
/// elsewhere). A plain value type.
struct HeightMap {
  /// Side of a cell, m. Default 0 (an empty map).
  double resolution{0.0};
  /// The (min x, min y) corner of cell (0, 0), m.
  Eigen::Vector2d origin{Eigen::Vector2d::Zero()};
  int nx{0};
  int ny{0};
  /// nx * ny cell states.
  std::vector<CellState> state;
  /// nx * ny heights, m: the z of the top surface of kSurface cells; NaN for the others.
  std::vector<double> height;

  /// The storage index of cell (ix, iy). @pre 0 <= ix < nx, 0 <= iy < ny.
  [[nodiscard]] std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(ix);
  }
  /// The centre of cell (ix, iy), m.
  [[nodiscard]] Eigen::Vector2d CellCenter(int ix, int iy) const {
    return origin + resolution * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  /// nx * ny.
  [[nodiscard]] std::size_t num_cells() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  }
  /// The number of cells in the given state.
  [[nodiscard]] std::size_t CountCells(CellState s) const;
};

/// An empty map of nx x ny kUnknown cells (heights NaN).
/// @throws std::invalid_argument if resolution is not finite and > 0, origin is not finite, or
///   nx or ny is negative.
[[nodiscard]] HeightMap MakeUnknownHeightMap(double resolution, const Eigen::Vector2d& origin,
                                             int nx, int ny);

/// Checks the HeightMap invariants.
/// @throws std::invalid_argument naming the first broken invariant.
void CheckHeightMap(const HeightMap& map);

}  // namespace terrain_io

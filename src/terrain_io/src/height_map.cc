#include "terrain_io/height_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "convex_polygon.h"

namespace terrain_io {

std::size_t HeightMap::CountCells(CellState s) const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), s));
}

HeightMap MakeUnknownHeightMap(double resolution, const Eigen::Vector2d& origin, int nx, int ny) {
  if (!std::isfinite(resolution) || !(resolution > 0) || !origin.allFinite() || nx < 0 ||
      ny < 0) {
    throw std::invalid_argument("MakeUnknownHeightMap: need a finite resolution > 0, a finite "
                                "origin and nx, ny >= 0; got resolution " +
                                internal::FormatDouble(resolution) + ", nx " +
                                std::to_string(nx) + ", ny " + std::to_string(ny));
  }
  HeightMap map;
  map.resolution = resolution;
  map.origin = origin;
  map.nx = nx;
  map.ny = ny;
  map.state.assign(map.num_cells(), CellState::kUnknown);
  map.height.assign(map.num_cells(), std::numeric_limits<double>::quiet_NaN());
  return map;
}

void CheckHeightMap(const HeightMap& map) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("HeightMap: " + what);
  };
  if (!std::isfinite(map.resolution) || !(map.resolution > 0)) {
    fail("resolution " + internal::FormatDouble(map.resolution) + " must be finite and > 0");
  }
  if (!map.origin.allFinite()) fail("origin is not finite");
  if (map.nx < 0 || map.ny < 0) fail("nx and ny must be >= 0");
  if (map.state.size() != map.num_cells() || map.height.size() != map.num_cells()) {
    fail("expected " + std::to_string(map.num_cells()) + " states and heights, got " +
         std::to_string(map.state.size()) + " and " + std::to_string(map.height.size()));
  }
  for (std::size_t i = 0; i < map.num_cells(); ++i) {
    const bool surface = map.state[i] == CellState::kSurface;
    if (map.state[i] != CellState::kSurface && map.state[i] != CellState::kFree &&
        map.state[i] != CellState::kUnknown) {
      fail("cell " + std::to_string(i) + " has an invalid state");
    }
    if (surface != std::isfinite(map.height[i])) {
      fail("cell " + std::to_string(i) +
           (surface ? " is a surface cell without a finite height"
                    : " is not a surface cell but has a finite height"));
    }
  }
}

}  // namespace terrain_io

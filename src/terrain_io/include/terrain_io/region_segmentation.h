#pragma once

#include <cstddef>
#include <vector>

#include "terrain_io/height_map.h"

namespace terrain_io {

/// Options of SegmentHeightMap(). Lengths in m, areas in m^2.
struct SegmentationOptions {
  /// Two 4-neighbouring cells can be in the same region only if their heights differ by at most
  /// this. Must exceed one voxel, since a flat surface seen through voxels steps by one voxel
  /// where it is slightly tilted or noisy. > 0. Default 0.05.
  double max_step = 0.05;
  /// A cell joins a region only if its height is within this of the region's mean height at
  /// that moment, which keeps regions flat (a long gentle ramp becomes several bands) and the
  /// mean a faithful height of the region. > 0. Default 0.05.
  double max_deviation = 0.05;
  /// A surface cell is walkable if the least-squares plane through it and the surface cells of
  /// its window (see slope_window) that are within max_step of it is at most this steep.
  /// Only those cells count, so a stone's edge next to a drop is as flat as its middle.
  /// Windows that do not determine a plane (fewer than 3 non-collinear cells) count as flat.
  /// Degrees, in [0, 90). Default 25.
  double max_slope_deg = 25.0;
  /// Half side of the plane-fit window, cells: (2 w + 1)^2 cells. In [1, 10]. Default 2.
  int slope_window = 2;
  /// Regions with less area are dropped: no foot fits. >= 0. Default 0.005 (a disc of Spot's
  /// foot radius, 0.036 m, has 0.0041).
  double min_region_area = 0.005;
};

/// A flat, walkable region: a 4-connected set of cells.
struct Region {
  /// Storage indices (HeightMap::index) of its cells, the seed first.
  std::vector<std::size_t> cells;
  /// Mean, lowest and highest height of its cells, m.
  double mean_height{0.0};
  double min_height{0.0};
  double max_height{0.0};
  /// cells.size() * resolution^2, m^2.
  double area{0.0};
};

/// Counts of SegmentHeightMap().
struct SegmentationStats {
  std::size_t surface_cells{0};
  /// Surface cells steeper than max_slope_deg.
  std::size_t steep_cells{0};
  /// Surface cells that are not steep.
  std::size_t walkable_cells{0};
  /// Regions kept / dropped for their size, and the cells of the dropped ones.
  std::size_t regions{0};
  std::size_t regions_dropped_small{0};
  std::size_t cells_dropped_small{0};
  /// Area of the largest region found (kept or not), m^2.
  double largest_region_area{0.0};
};

/// The result of SegmentHeightMap().
struct Segmentation {
  /// One entry per cell: the index of its region in `regions`, or -1.
  std::vector<int> labels;
  std::vector<Region> regions;
  SegmentationStats stats;
};

/// Splits the walkable cells of a height map into flat regions by region growing (breadth-first
/// from the first unlabelled walkable cell in storage order, 4-neighbours, within max_step of the
/// neighbour and max_deviation of the region's running mean), and drops the regions smaller than
/// min_region_area. Deterministic.
/// @throws std::invalid_argument if the map breaks the HeightMap invariants or an option is out
///   of range.
[[nodiscard]] Segmentation SegmentHeightMap(const HeightMap& map,
                                            const SegmentationOptions& options = {});

/// Checks SegmentationOptions. @throws std::invalid_argument naming the first bad option.
void CheckSegmentationOptions(const SegmentationOptions& options);

}  // namespace terrain_io

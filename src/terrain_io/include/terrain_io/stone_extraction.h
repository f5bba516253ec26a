#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "terrain_io/convex_decomposition.h"
#include "terrain_io/height_map.h"
#include "terrain_io/region_segmentation.h"
#include "terrain_io/stone.h"
#include "terrain_io/terrain_error.h"

namespace terrain_io {

/// Options of ExtractStones(). Lengths in m, areas in m^2.
struct StoneExtractionOptions {
  /// Safety margin (the paper's conservative terrain, Fig. 3b): every convex piece is shrunk by
  /// this, so a foot centre anywhere on a stone keeps the whole foot on the surface. Spot's foot
  /// radius (0.036) plus a few centimetres. Should exceed half a cell diagonal (the outline
  /// follows the outer cell edges). >= 0. Default 0.06.
  double margin = 0.06;
  /// Stones (after shrinking) with less area are dropped. >= 0. Default 0.0025 (5 cm x 5 cm).
  double min_stone_area = 0.0025;
  /// Pockets up to this many cells deep are bridged by the convex decomposition (see
  /// ConvexDecompositionOptions::concavity_tolerance, which is this times the map resolution).
  /// A piece of concavity d is shrunk by margin + d / 2: its hull edge moved to the middle of the
  /// staircase it bridges, the unbiased estimate of a straight edge seen through the cells.
  /// >= 0. Default 1.5.
  double concavity_cells = 1.5;
  /// After shrinking, vertices closer than this to the line through their two neighbours are
  /// removed (each removal only cuts a thin triangle off the stone). >= 0. Default 0.003.
  double simplify_tolerance = 0.003;
  /// At most this many convex pieces per region (ConvexDecompositionOptions::max_parts).
  /// Default 1024.
  int max_pieces_per_region = 1024;
  SegmentationOptions segmentation;
};

/// Checks StoneExtractionOptions (and its SegmentationOptions) without extracting anything.
/// @throws std::invalid_argument naming the first bad option.
void CheckStoneExtractionOptions(const StoneExtractionOptions& options);

/// Counts and times of ExtractStones().
struct StoneExtractionStats {
  std::size_t cells{0};
  std::size_t surface_cells{0};
  std::size_t free_cells{0};
  std::size_t unknown_cells{0};
  SegmentationStats segmentation;
  /// Convex pieces of all regions, pieces dropped (vanished when shrunk, or below
  /// min_stone_area), stones written.
  std::size_t pieces{0};
  std::size_t pieces_dropped{0};
  std::size_t stones{0};
  int cuts{0};
  int merges{0};
  /// Parts the decomposition dropped (slivers, or parts with holes left at the piece limit) and
  /// regions that reached max_pieces_per_region.
  int parts_dropped{0};
  int regions_at_piece_limit{0};
  double segmentation_ms{0.0};
  double outline_ms{0.0};
  double decomposition_ms{0.0};
  double total_ms{0.0};
};

/// The result of ExtractStones().
struct StoneExtraction {
  /// Named "r<region>_<piece>", in region order; z = the region's mean height.
  std::vector<Stone> stones;
  /// For each stone, its region's index in `segmentation.regions`.
  std::vector<int> stone_region;
  Segmentation segmentation;
  StoneExtractionStats stats;
};

/// Height map -> stepping stones: SegmentHeightMap(), then per region RegionOutline(),
/// DecomposeConvex(), every piece shrunk by margin + concavity / 2 (Stone::Shrunk), simplified,
/// and kept if its area is at least min_stone_area. Every stone is a valid Stone (convex,
/// non-degenerate) and lies inside its region's outline shrunk by margin - concavity / 2.
/// @param source_name  used as TerrainError::file().
/// @throws TerrainError (file = source_name) if there is no walkable region ("no walkable
///   region: ...", with the counts of surface, steep and walkable cells and the largest region)
///   or no stone survives the margin and min_stone_area.
/// @throws std::invalid_argument if the map breaks the HeightMap invariants or an option is out
///   of range.
[[nodiscard]] StoneExtraction ExtractStones(const HeightMap& map,
                                            const StoneExtractionOptions& options = {},
                                            const std::string& source_name = "<height map>");

}  // namespace terrain_io

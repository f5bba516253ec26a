#pragma once

#include "terrain_io/height_map.h"
#include "terrain_io/polygon_with_holes.h"
#include "terrain_io/region_segmentation.h"

namespace terrain_io {

/// The boundary polygon of regions[region]: the outline of the union of its cells (along the cell
/// edges, collinear lattice points removed), counter-clockwise, with one clockwise hole per
/// group of enclosed non-region cells. Where two region cells touch only at a corner the outline
/// passes through that corner once per side, so every ring is simple (for a 4-connected region
/// there is exactly one outer ring); holes may touch the outer ring or each other at a corner.
/// Coordinates in m (map.origin + lattice point * resolution).
/// @throws std::invalid_argument if region is not an index of segmentation.regions or the
///   segmentation does not belong to map (label count).
[[nodiscard]] PolygonWithHoles RegionOutline(const HeightMap& map,
                                             const Segmentation& segmentation, int region);

}  // namespace terrain_io

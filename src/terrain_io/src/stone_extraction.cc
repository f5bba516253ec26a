#include "terrain_io/stone_extraction.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "convex_polygon.h"
#include "terrain_io/region_outline.h"
#include "option_check.h"
#include "wall_clock.h"

namespace terrain_io {
namespace {

using Clock = std::chrono::steady_clock;
using internal::MillisecondsSince;


using internal::Cross;

// Removes, smallest first, convex-polygon vertices closer than tol to the line through their
// neighbours (each removal cuts a triangle off, so the result is inside the input).
std::vector<Eigen::Vector2d> Simplify(std::vector<Eigen::Vector2d> v, double tol) {
  while (v.size() > 3) {
    std::size_t best = v.size();
    double best_height = tol;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d& a = v[(i + v.size() - 1) % v.size()];
      const Eigen::Vector2d& c = v[(i + 1) % v.size()];
      const double base = (c - a).norm();
      if (base <= 0) continue;
      const double height = Cross(v[i] - a, c - a) / base;  // > 0: v[i] bulges outwards (CCW).
      if (height <= best_height) {
        best_height = height;
        best = i;
      }
    }
    if (best == v.size()) break;
    v.erase(v.begin() + static_cast<std::ptrdiff_t>(best));
  }
  return v;
}

std::string Format(double x) { return internal::FormatDouble(std::round(x * 1e6) / 1e6); }

}  // namespace

void CheckStoneExtractionOptions(const StoneExtractionOptions& o) {
  const internal::OptionCheck Require("StoneExtractionOptions");
  Require(std::isfinite(o.margin) && o.margin >= 0,
          "margin = " + internal::FormatDouble(o.margin) + " must be finite and >= 0");
  Require(std::isfinite(o.min_stone_area) && o.min_stone_area >= 0,
          "min_stone_area = " + internal::FormatDouble(o.min_stone_area) +
              " must be finite and >= 0");
  Require(std::isfinite(o.concavity_cells) && o.concavity_cells >= 0,
          "concavity_cells = " + internal::FormatDouble(o.concavity_cells) +
              " must be finite and >= 0");
  Require(std::isfinite(o.simplify_tolerance) && o.simplify_tolerance >= 0,
          "simplify_tolerance = " + internal::FormatDouble(o.simplify_tolerance) +
              " must be finite and >= 0");
  Require(o.max_pieces_per_region >= 1, "max_pieces_per_region must be >= 1");
  CheckSegmentationOptions(o.segmentation);
}

StoneExtraction ExtractStones(const HeightMap& map, const StoneExtractionOptions& o,
                              const std::string& source_name) {
  const auto t0 = Clock::now();
  CheckStoneExtractionOptions(o);

  StoneExtraction out;
  StoneExtractionStats& stats = out.stats;
  out.segmentation = SegmentHeightMap(map, o.segmentation);
  const Segmentation& seg = out.segmentation;
  stats.cells = map.num_cells();
  stats.surface_cells = map.CountCells(CellState::kSurface);
  stats.free_cells = map.CountCells(CellState::kFree);
  stats.unknown_cells = map.CountCells(CellState::kUnknown);
  stats.segmentation = seg.stats;
  stats.segmentation_ms = MillisecondsSince(t0);
  if (seg.regions.empty()) {
    throw TerrainError(
        source_name, "",
        "no walkable region: " + std::to_string(seg.stats.surface_cells) + " surface cells, " +
            std::to_string(seg.stats.steep_cells) + " steeper than " +
            Format(o.segmentation.max_slope_deg) + " deg, " +
            std::to_string(seg.stats.walkable_cells) + " walkable; the largest flat region has " +
            Format(seg.stats.largest_region_area) + " m^2 < min_region_area " +
            Format(o.segmentation.min_region_area) + " m^2");
  }

  ConvexDecompositionOptions decomposition;
  decomposition.concavity_tolerance = o.concavity_cells * map.resolution;
  decomposition.max_parts = o.max_pieces_per_region;
  for (std::size_t r = 0; r < seg.regions.size(); ++r) {
    const auto t1 = Clock::now();
    const PolygonWithHoles outline = RegionOutline(map, seg, static_cast<int>(r));
    stats.outline_ms += MillisecondsSince(t1);
    const auto t2 = Clock::now();
    const ConvexDecomposition pieces = DecomposeConvex(outline, decomposition);
    stats.cuts += pieces.cuts;
    stats.merges += pieces.merges;
    stats.parts_dropped += pieces.parts_dropped;
    if (pieces.part_limit_reached) ++stats.regions_at_piece_limit;
    stats.pieces += pieces.pieces.size();
    int k = 0;
    for (const ConvexPiece& piece : pieces.pieces) {
      const std::string name = "r" + std::to_string(r) + "_" + std::to_string(k);
      std::optional<Stone> stone;
      try {
        stone = Stone(name, piece.vertices, seg.regions[r].mean_height)
                    .Shrunk(o.margin + 0.5 * piece.concavity);
        if (stone && o.simplify_tolerance > 0) {
          stone = Stone(name, Simplify(stone->vertices(), o.simplify_tolerance), stone->z());
        }
      } catch (const std::invalid_argument&) {
        stone.reset();  // Degenerate after shrinking or simplifying: nothing usable is left.
      }
      if (!stone || stone->Area() < o.min_stone_area) {
        ++stats.pieces_dropped;
        continue;
      }
      out.stones.push_back(std::move(*stone));
      out.stone_region.push_back(static_cast<int>(r));
      ++k;
    }
    stats.decomposition_ms += MillisecondsSince(t2);
  }
  stats.stones = out.stones.size();
  stats.total_ms = MillisecondsSince(t0);
  if (out.stones.empty()) {
    throw TerrainError(source_name, "",
                       "no stone left: the " + std::to_string(seg.regions.size()) +
                           " walkable regions give " + std::to_string(stats.pieces) +
                           " convex pieces, but each vanishes when shrunk by the margin " +
                           Format(o.margin) + " m or is smaller than min_stone_area " +
                           Format(o.min_stone_area) + " m^2");
  }
  return out;
}

}  // namespace terrain_io

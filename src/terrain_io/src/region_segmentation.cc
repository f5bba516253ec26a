#include "terrain_io/region_segmentation.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "convex_polygon.h"
#include "option_check.h"

namespace terrain_io {
namespace {

using internal::kPi;


// Walkability of every cell (see SegmentationOptions::max_slope_deg).
std::vector<std::uint8_t> WalkableCells(const HeightMap& map, const SegmentationOptions& o,
                                        SegmentationStats* stats) {
  std::vector<std::uint8_t> walkable(map.num_cells(), 0);
  const double tan_max = std::tan(o.max_slope_deg * kPi / 180.0);
  const double tan2_max = tan_max * tan_max;
  const int w = o.slope_window;
  const double r = map.resolution;
  for (int iy = 0; iy < map.ny; ++iy) {
    for (int ix = 0; ix < map.nx; ++ix) {
      const std::size_t i = map.index(ix, iy);
      if (map.state[i] != CellState::kSurface) continue;
      ++stats->surface_cells;
      const double h0 = map.height[i];
      // Least squares dz = a + b u + c v over the window, u, v, dz relative to the cell.
      double n = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0, sw = 0, suw = 0, svw = 0;
      for (int dy = -w; dy <= w; ++dy) {
        const int y = iy + dy;
        if (y < 0 || y >= map.ny) continue;
        for (int dx = -w; dx <= w; ++dx) {
          const int x = ix + dx;
          if (x < 0 || x >= map.nx) continue;
          const std::size_t j = map.index(x, y);
          if (map.state[j] != CellState::kSurface) continue;
          const double dz = map.height[j] - h0;
          if (std::abs(dz) > o.max_step) continue;
          const double u = dx * r, v = dy * r;
          n += 1;
          su += u;
          sv += v;
          suu += u * u;
          suv += u * v;
          svv += v * v;
          sw += dz;
          suw += u * dz;
          svw += v * dz;
        }
      }
      bool flat = true;
      if (n >= 3) {
        Eigen::Matrix3d m;
        m << n, su, sv, su, suu, suv, sv, suv, svv;
        // Scale-free degeneracy test: collinear cells make the u-v covariance singular.
        const double cuu = suu / n - (su / n) * (su / n), cvv = svv / n - (sv / n) * (sv / n);
        const double cuv = suv / n - (su / n) * (sv / n);
        if (cuu * cvv - cuv * cuv > 1e-6 * r * r * r * r) {
          const Eigen::Vector3d abc = m.ldlt().solve(Eigen::Vector3d(sw, suw, svw));
          flat = abc(1) * abc(1) + abc(2) * abc(2) <= tan2_max;
        }
      }
      if (flat) {
        walkable[i] = 1;
        ++stats->walkable_cells;
      } else {
        ++stats->steep_cells;
      }
    }
  }
  return walkable;
}

}  // namespace

void CheckSegmentationOptions(const SegmentationOptions& o) {
  const internal::OptionCheck Require("SegmentationOptions");
  Require(std::isfinite(o.max_step) && o.max_step > 0,
          "max_step = " + internal::FormatDouble(o.max_step) + " must be finite and > 0");
  Require(std::isfinite(o.max_deviation) && o.max_deviation > 0,
          "max_deviation = " + internal::FormatDouble(o.max_deviation) +
              " must be finite and > 0");
  Require(std::isfinite(o.max_slope_deg) && o.max_slope_deg >= 0 && o.max_slope_deg < 90,
          "max_slope_deg = " + internal::FormatDouble(o.max_slope_deg) + " must be in [0, 90)");
  Require(o.slope_window >= 1 && o.slope_window <= 10,
          "slope_window = " + std::to_string(o.slope_window) + " must be in [1, 10]");
  Require(std::isfinite(o.min_region_area) && o.min_region_area >= 0,
          "min_region_area = " + internal::FormatDouble(o.min_region_area) +
              " must be finite and >= 0");
}

Segmentation SegmentHeightMap(const HeightMap& map, const SegmentationOptions& o) {
  CheckHeightMap(map);
  CheckSegmentationOptions(o);
  Segmentation out;
  const std::vector<std::uint8_t> walkable = WalkableCells(map, o, &out.stats);
  out.labels.assign(map.num_cells(), -1);
  constexpr int kDropped = -2;  // Temporarily marks cells of small regions.
  const double cell_area = map.resolution * map.resolution;
  std::vector<std::size_t> queue;
  for (std::size_t seed = 0; seed < map.num_cells(); ++seed) {
    if (!walkable[seed] || out.labels[seed] != -1) continue;
    const int label = static_cast<int>(out.regions.size());
    Region region;
    region.cells.push_back(seed);
    out.labels[seed] = label;
    double sum = map.height[seed];
    // The cells list doubles as the breadth-first queue.
    for (std::size_t head = 0; head < region.cells.size(); ++head) {
      const std::size_t c = region.cells[head];
      const int cx = static_cast<int>(c % static_cast<std::size_t>(map.nx));
      const int cy = static_cast<int>(c / static_cast<std::size_t>(map.nx));
      const double hc = map.height[c];
      const int nbr[4][2] = {{cx + 1, cy}, {cx - 1, cy}, {cx, cy + 1}, {cx, cy - 1}};
      for (const auto& p : nbr) {
        if (p[0] < 0 || p[0] >= map.nx || p[1] < 0 || p[1] >= map.ny) continue;
        const std::size_t n = map.index(p[0], p[1]);
        if (!walkable[n] || out.labels[n] != -1) continue;
        const double hn = map.height[n];
        const double mean = sum / static_cast<double>(region.cells.size());
        if (std::abs(hn - hc) > o.max_step || std::abs(hn - mean) > o.max_deviation) continue;
        out.labels[n] = label;
        sum += hn;
        region.cells.push_back(n);
      }
    }
    region.area = static_cast<double>(region.cells.size()) * cell_area;
    out.stats.largest_region_area = std::max(out.stats.largest_region_area, region.area);
    if (region.area < o.min_region_area) {
      for (const std::size_t c : region.cells) out.labels[c] = kDropped;
      ++out.stats.regions_dropped_small;
      out.stats.cells_dropped_small += region.cells.size();
      continue;
    }
    region.mean_height = sum / static_cast<double>(region.cells.size());
    region.min_height = std::numeric_limits<double>::infinity();
    region.max_height = -std::numeric_limits<double>::infinity();
    for (const std::size_t c : region.cells) {
      region.min_height = std::min(region.min_height, map.height[c]);
      region.max_height = std::max(region.max_height, map.height[c]);
    }
    out.regions.push_back(std::move(region));
  }
  for (int& label : out.labels) {
    if (label == kDropped) label = -1;
  }
  out.stats.regions = out.regions.size();
  return out;
}

}  // namespace terrain_io

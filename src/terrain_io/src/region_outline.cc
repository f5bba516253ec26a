#include "terrain_io/region_outline.h"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "convex_polygon.h"

namespace terrain_io {
namespace {

// Directions of boundary edges: +x, +y, -x, -y (a left turn adds 1).
constexpr int kDx[4] = {1, 0, -1, 0};
constexpr int kDy[4] = {0, 1, 0, -1};

struct Edge {
  std::int64_t x, y;  // Start lattice point.
  int dir;
  bool used;
};

}  // namespace

double Area(const PolygonWithHoles& polygon) {
  double area = internal::SignedArea(polygon.outer);
  for (const auto& hole : polygon.holes) area += internal::SignedArea(hole);  // Holes are CW.
  return area;
}

PolygonWithHoles RegionOutline(const HeightMap& map, const Segmentation& segmentation,
                               int region) {
  if (segmentation.labels.size() != map.num_cells()) {
    throw std::invalid_argument("RegionOutline: the segmentation has " +
                                std::to_string(segmentation.labels.size()) +
                                " labels, the map " + std::to_string(map.num_cells()) + " cells");
  }
  if (region < 0 || region >= static_cast<int>(segmentation.regions.size())) {
    throw std::invalid_argument("RegionOutline: region " + std::to_string(region) +
                                " does not exist (there are " +
                                std::to_string(segmentation.regions.size()) + ")");
  }
  const auto& labels = segmentation.labels;
  auto inside = [&](std::int64_t x, std::int64_t y) {
    return x >= 0 && y >= 0 && x < map.nx && y < map.ny &&
           labels[map.index(static_cast<int>(x), static_cast<int>(y))] == region;
  };
  // Boundary edges with the region on their left, keyed by start lattice point.
  std::vector<Edge> edges;
  std::unordered_map<std::int64_t, std::array<int, 2>> outgoing;
  const std::int64_t stride = static_cast<std::int64_t>(map.nx) + 1;
  auto add = [&](std::int64_t x, std::int64_t y, int dir) {
    const std::int64_t key = y * stride + x;
    auto [it, inserted] = outgoing.try_emplace(key, std::array<int, 2>{-1, -1});
    (it->second[0] < 0 ? it->second[0] : it->second[1]) = static_cast<int>(edges.size());
    edges.push_back(Edge{x, y, dir, false});
  };
  for (const std::size_t c : segmentation.regions[static_cast<std::size_t>(region)].cells) {
    const std::int64_t x = static_cast<std::int64_t>(c % static_cast<std::size_t>(map.nx));
    const std::int64_t y = static_cast<std::int64_t>(c / static_cast<std::size_t>(map.nx));
    if (!inside(x, y - 1)) add(x, y, 0);          // Bottom side, towards +x.
    if (!inside(x + 1, y)) add(x + 1, y, 1);      // Right side, towards +y.
    if (!inside(x, y + 1)) add(x + 1, y + 1, 2);  // Top side, towards -x.
    if (!inside(x - 1, y)) add(x, y + 1, 3);      // Left side, towards -y.
  }

  PolygonWithHoles out;
  for (std::size_t first = 0; first < edges.size(); ++first) {
    if (edges[first].used) continue;
    std::vector<Eigen::Vector2d> ring;
    std::size_t e = first;
    int previous_dir = -1;
    while (!edges[e].used) {
      Edge& edge = edges[e];
      edge.used = true;
      if (edge.dir != previous_dir) {  // Keep corners only.
        ring.push_back(map.origin + map.resolution * Eigen::Vector2d(static_cast<double>(edge.x),
                                                                     static_cast<double>(edge.y)));
      }
      previous_dir = edge.dir;
      const std::int64_t nx = edge.x + kDx[edge.dir], ny = edge.y + kDy[edge.dir];
      const std::array<int, 2>& next = outgoing.at(ny * stride + nx);
      if (next[1] < 0) {
        e = static_cast<std::size_t>(next[0]);
      } else {
        // Two region cells meet at this point diagonally: turn right, so that each ring goes
        // around one of the two non-region cells and stays simple.
        const int right = (edge.dir + 3) % 4;
        e = static_cast<std::size_t>(edges[static_cast<std::size_t>(next[0])].dir == right
                                         ? next[0]
                                         : next[1]);
      }
    }
    // The ring closed on its first edge: drop its first corner if the last edge continues it.
    if (ring.size() > 1 && edges[e].dir == previous_dir) ring.erase(ring.begin());
    if (internal::SignedArea(ring) > 0) {
      if (!out.outer.empty()) {
        throw std::logic_error("RegionOutline: region " + std::to_string(region) +
                               " is not 4-connected");
      }
      out.outer = std::move(ring);
    } else {
      out.holes.push_back(std::move(ring));
    }
  }
  return out;
}

}  // namespace terrain_io

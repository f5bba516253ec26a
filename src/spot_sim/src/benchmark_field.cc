#include "spot_sim/benchmark_field.h"

#include <time.h>

#include <algorithm>
#include <exception>
#include <sstream>

namespace spot_sim {

terrain_io::GridTerrainOptions DefaultBenchmarkGrid() {
  terrain_io::GridTerrainOptions grid;
  grid.rows = 2;
  grid.cols = 6;
  grid.stone_size = 0.3;
  grid.gap = 0.08;
  grid.max_rotation_deg = 10.0;
  grid.size_jitter = 0.1;
  return grid;
}

BenchmarkField MakeBenchmarkField(const BenchmarkFieldOptions& options, std::uint64_t seed) {
  terrain_io::GridTerrainOptions grid = options.grid;
  grid.seed = seed;
  BenchmarkField f;
  f.terrain = terrain_io::GenerateGridTerrain(grid);
  if (options.start_platform > 0) f.terrain = WithStartPlatform(f.terrain, options.start_platform);
  f.plan_terrain = options.plan_shrink > 0 ? terrain_io::ShrinkTerrain(f.terrain, options.plan_shrink)
                                           : f.terrain;
  return f;
}

terrain_io::Terrain WithStartPlatform(const terrain_io::Terrain& t, double length) {
  double x_max = -1e9, x_min = 1e9, y_min = 1e9, y_max = -1e9;
  std::vector<terrain_io::Stone> rest;
  for (const auto& s : t.stones) {
    double cx = 0.0;
    for (const auto& v : s.vertices()) cx += v.x() / static_cast<double>(s.vertices().size());
    if (cx > 0.05) {
      rest.push_back(s);
      continue;
    }
    for (const auto& v : s.vertices()) {
      x_max = std::max(x_max, v.x());
      x_min = std::min(x_min, v.x());
      y_min = std::min(y_min, v.y());
      y_max = std::max(y_max, v.y());
    }
  }
  terrain_io::Terrain out = t;
  out.stones.clear();
  const double x0 = x_min - length;
  out.stones.emplace_back("start", std::vector<Eigen::Vector2d>{{x0, y_min}, {x_max, y_min},
                                                                {x_max, y_max}, {x0, y_max}},
                          0.0);
  out.stones.insert(out.stones.end(), rest.begin(), rest.end());
  const double xf = x_max - 0.1;
  out.start.left = Eigen::Vector2d(xf, 0.165);
  out.start.right = Eigen::Vector2d(xf, -0.165);
  return out;
}

bool ParseSeedList(const std::string& text, std::vector<std::uint64_t>* seeds) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto dots = item.find("..");
    try {
      if (dots == std::string::npos) {
        seeds->push_back(std::stoull(item));
      } else {
        const auto a = std::stoull(item.substr(0, dots)), b = std::stoull(item.substr(dots + 2));
        for (auto s = a; s <= b; ++s) seeds->push_back(s);
      }
    } catch (const std::exception&) {
      return false;
    }
  }
  return !seeds->empty();
}

bool ReadAll(int fd, void* buf, std::size_t n) {
  auto* p = static_cast<char*>(buf);
  while (n > 0) {
    const ssize_t k = ::read(fd, p, n);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

bool WriteAll(int fd, const void* buf, std::size_t n) {
  const auto* p = static_cast<const char*>(buf);
  while (n > 0) {
    const ssize_t k = ::write(fd, p, n);
    if (k <= 0) return false;
    p += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

}  // namespace spot_sim

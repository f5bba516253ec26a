#include "terrain_io/terrain_generator.h"

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "convex_polygon.h"

namespace terrain_io {
namespace {

constexpr double kPi = 3.14159265358979323846;

using internal::FormatDouble;

// Uniform in [0, 1) from the top 53 bits: unlike std::uniform_real_distribution, this is the same
// on every standard library.
double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("GridTerrainOptions: " + what);
}

std::vector<Eigen::Vector2d> Rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

std::vector<Eigen::Vector2d> MirrorY(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<Eigen::Vector2d> mirrored;
  for (const Eigen::Vector2d& v : polygon) mirrored.emplace_back(v.x(), -v.y());
  return mirrored;  // Now CW; Stone reorders it.
}

}  // namespace

void CheckGridTerrainOptions(const GridTerrainOptions& o) {
  Require(o.rows >= 1, "rows = " + std::to_string(o.rows) + " must be >= 1");
  Require(o.cols >= 2, "cols = " + std::to_string(o.cols) + " must be >= 2");
  Require(static_cast<long long>(o.rows) * o.cols <= 1000000,
          "rows * cols = " + std::to_string(static_cast<long long>(o.rows) * o.cols) +
              " must be <= 1000000");
  Require(std::isfinite(o.stone_size) && o.stone_size > 0,
          "stone_size = " + FormatDouble(o.stone_size) + " must be finite and > 0");
  Require(std::isfinite(o.gap) && o.gap >= 0,
          "gap = " + FormatDouble(o.gap) + " must be finite and >= 0");
  Require(std::isfinite(o.max_rotation_deg) && o.max_rotation_deg >= 0 &&
              o.max_rotation_deg <= 90,
          "max_rotation_deg = " + FormatDouble(o.max_rotation_deg) + " must be in [0, 90]");
  Require(std::isfinite(o.size_jitter) && o.size_jitter >= 0 && o.size_jitter < 1,
          "size_jitter = " + FormatDouble(o.size_jitter) + " must be in [0, 1)");
  Require(std::isfinite(o.missing_probability) && o.missing_probability >= 0 &&
              o.missing_probability <= 1,
          "missing_probability = " + FormatDouble(o.missing_probability) +
              " must be in [0, 1]");
  Require(std::isfinite(o.shrink) && o.shrink >= 0,
          "shrink = " + FormatDouble(o.shrink) + " must be finite and >= 0");
}

Terrain GenerateGridTerrain(const GridTerrainOptions& o) {
  CheckGridTerrainOptions(o);
  std::mt19937_64 rng(o.seed);
  const double pitch = o.stone_size + o.gap;
  const double row_offset = 0.5 * (o.rows - 1);
  const int start_row = o.rows / 2;

  std::vector<std::vector<Eigen::Vector2d>> polygons;
  int start_index = -1;
  for (int c = 0; c < o.cols; ++c) {
    for (int r = 0; r < o.rows; ++r) {
      // Always draw all three numbers, so that one option does not shift the others' streams.
      const double u_missing = Uniform01(&rng);
      const double u_size = Uniform01(&rng);
      const double u_rotation = Uniform01(&rng);
      const bool edge_column = c == 0 || c == o.cols - 1;
      if (!edge_column && u_missing < o.missing_probability) continue;
      const double angle = o.max_rotation_deg * (2.0 * u_rotation - 1.0) * kPi / 180.0;
      const double cos_a = std::cos(angle);
      const double sin_a = std::sin(angle);
      const double half = 0.5 * o.stone_size * (1.0 - o.size_jitter * u_size) /
                          (std::abs(cos_a) + std::abs(sin_a));
      const Eigen::Vector2d center(c * pitch, (r - row_offset) * pitch);
      std::vector<Eigen::Vector2d> square;
      const double corners[4][2] = {{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}};
      for (const auto& corner : corners) {
        const double sx = corner[0] * half;
        const double sy = corner[1] * half;
        square.push_back(center + Eigen::Vector2d(cos_a * sx - sin_a * sy, sin_a * sx + cos_a * sy));
      }
      if (c == 0 && r == start_row) start_index = static_cast<int>(polygons.size());
      polygons.push_back(std::move(square));
    }
  }

  Terrain terrain;
  std::optional<Stone> start_stone;
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    std::optional<Stone> stone =
        Stone("s" + std::to_string(terrain.stones.size()), std::move(polygons[i]))
            .Shrunk(o.shrink);
    if (static_cast<int>(i) == start_index) {
      if (!stone) {
        throw std::invalid_argument("GridTerrainOptions: shrink = " + FormatDouble(o.shrink) +
                                    " removes the start stone (column 0, row " +
                                    std::to_string(start_row) + ")");
      }
      start_stone = stone;
    }
    if (stone) terrain.stones.push_back(std::move(*stone));
  }

  // Both front feet on the start stone, a quarter of its inscribed diameter apart in y.
  const Eigen::Vector2d center = start_stone->Centroid();
  const double inradius = (start_stone->b() - start_stone->A() * center).minCoeff();
  const Eigen::Vector2d offset(0.0, 0.5 * inradius);
  terrain.start.left = center + offset;
  terrain.start.right = center - offset;

  const double x_last = (o.cols - 1) * pitch;
  terrain.goal = Rectangle(x_last - 0.5 * pitch, -row_offset * pitch - 0.5 * pitch,
                           x_last + 0.5 * pitch, row_offset * pitch + 0.5 * pitch);
  ValidateTerrain(terrain, "<GenerateGridTerrain>");
  return terrain;
}

Terrain SymmetricTerrain() {
  //        upper_0      upper_1      upper_2
  //  start                                      goal     (nothing near the x axis in between)
  //        lower_0      lower_1      lower_2
  const std::vector<std::pair<std::string, std::vector<Eigen::Vector2d>>> upper{
      {"0", Rectangle(0.6, 0.25, 0.9, 0.6)},
      {"1", {{1.0, 0.3}, {1.3, 0.3}, {1.27, 0.65}, {1.03, 0.65}}},
      {"2", Rectangle(1.4, 0.25, 1.7, 0.6)}};
  Terrain terrain;
  terrain.stones.emplace_back("start", Rectangle(0.0, -0.3, 0.5, 0.3));
  for (const auto& [suffix, polygon] : upper) {
    terrain.stones.emplace_back("upper_" + suffix, polygon);
    terrain.stones.emplace_back("lower_" + suffix, MirrorY(polygon));
  }
  terrain.stones.emplace_back("goal", Rectangle(1.8, -0.3, 2.3, 0.3));
  // Feet near the front of the start stone: the first stones are one step (0.4 m) away.
  // Both feet can join either branch (the right foot reaches y = 0.25 from -0.1 in one 0.4 m step),
  // and each stone of a branch is one step (0.4 m in x) after the previous one.
  terrain.start.left = Eigen::Vector2d(0.4, 0.1);
  terrain.start.right = Eigen::Vector2d(0.4, -0.1);
  terrain.goal = Rectangle(1.8, -0.3, 2.3, 0.3);
  ValidateTerrain(terrain, "<SymmetricTerrain>");
  return terrain;
}

Terrain DefaultTerrain() {
  Terrain terrain;
  auto add = [&terrain](std::string name, std::vector<Eigen::Vector2d> polygon) {
    terrain.stones.emplace_back(std::move(name), std::move(polygon));
  };
  add("start", Rectangle(0.0, -0.4, 0.6, 0.4));
  add("a_up", {{0.8, 0.15}, {1.2, 0.2}, {1.15, 0.6}, {0.78, 0.55}});
  add("a_down", {{0.85, -0.55}, {1.2, -0.5}, {1.25, -0.1}, {0.82, -0.15}});
  add("b_up", {{1.45, 0.35}, {1.85, 0.4}, {1.8, 0.8}, {1.4, 0.7}});
  add("b_mid", {{1.4, -0.2}, {1.6, -0.28}, {1.8, -0.2}, {1.8, 0.15}, {1.45, 0.2}});
  add("b_down", {{1.45, -0.9}, {1.8, -0.85}, {1.85, -0.45}, {1.4, -0.5}});
  add("c_up", {{2.05, 0.3}, {2.45, 0.25}, {2.5, 0.7}, {2.1, 0.75}});
  add("c_down", {{2.0, -0.6}, {2.4, -0.65}, {2.45, -0.2}, {2.05, -0.15}});
  add("c_far", Rectangle(2.1, 1.1, 2.4, 1.4));
  add("d_up", {{2.7, 0.0}, {3.1, 0.05}, {3.05, 0.45}, {2.65, 0.4}});
  add("d_down", {{2.7, -0.7}, {3.05, -0.65}, {3.1, -0.3}, {2.75, -0.25}});
  add("e_up", Rectangle(3.25, 0.55, 3.45, 0.75));
  add("goal", Rectangle(3.4, -0.4, 4.0, 0.4));
  add("x_start", {{0.3, 0.6}, {0.6, 0.6}, {0.5, 0.9}});
  add("x_goal", {{3.2, -0.95}, {3.55, -0.9}, {3.45, -0.6}});
  // Feet near the front of the start stone: the first stones are one step (0.4 m) away.
  terrain.start.left = Eigen::Vector2d(0.5, 0.15);
  terrain.start.right = Eigen::Vector2d(0.5, -0.15);
  terrain.goal = Rectangle(3.4, -0.4, 4.0, 0.4);
  ValidateTerrain(terrain, "<DefaultTerrain>");
  return terrain;
}

}  // namespace terrain_io

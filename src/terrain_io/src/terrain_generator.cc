#include "terrain_io/terrain_generator.h"

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "convex_polygon.h"
#include "generator_util.h"
#include "option_check.h"

namespace terrain_io {
namespace {

using internal::kPi;

using internal::FormatDouble;

using internal::Rectangle;
using internal::Uniform01;



std::vector<Eigen::Vector2d> MirrorY(const std::vector<Eigen::Vector2d>& polygon) {
  std::vector<Eigen::Vector2d> mirrored;
  for (const Eigen::Vector2d& v : polygon) mirrored.emplace_back(v.x(), -v.y());
  return mirrored;  // Now CW; Stone reorders it.
}

}  // namespace

void CheckGridTerrainOptions(const GridTerrainOptions& o) {
  const internal::OptionCheck Require("GridTerrainOptions");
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
  Require(std::isfinite(o.max_height) && o.max_height >= 0 && o.max_height <= 1e3,
          "max_height = " + FormatDouble(o.max_height) + " must be in [0, 1000]");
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
  // Heights come from a stream of their own, so that max_height changes nothing else.
  std::mt19937_64 height_rng(o.seed ^ 0x9e3779b97f4a7c15ULL);
  for (std::size_t i = 0; i < polygons.size(); ++i) {
    const double z = o.max_height * Uniform01(&height_rng);
    std::optional<Stone> stone =
        Stone("s" + std::to_string(terrain.stones.size()), std::move(polygons[i]), z)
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
  // Two lanes of slightly irregular stones (left foot above the x axis, right foot below),
  // columns 0.36 m apart so that each foot can advance one column per 0.4 m step. Column 3 has
  // no upper stone (the left foot must use the middle one), column 5 is one wide stone for both
  // feet. Plannable with the default limits, and also with a left-right margin or a minimum
  // separation of the front feet (docs/formats.md).
  Terrain terrain;
  auto add = [&terrain](std::string name, std::vector<Eigen::Vector2d> polygon) {
    terrain.stones.emplace_back(std::move(name), std::move(polygon));
  };
  // A quadrilateral over [x0, x0 + 0.28] x [y0, y1] with its corners nudged by up to 0.02 m.
  auto quad = [](double x0, double y0, double y1, double a, double b) {
    const double x1 = x0 + 0.28;
    return std::vector<Eigen::Vector2d>{
        {x0 + a, y0}, {x1, y0 + b}, {x1 - b, y1}, {x0, y1 - a}};
  };
  add("start", Rectangle(0.0, -0.4, 0.5, 0.4));
  const double pitch = 0.36, first = 0.62;
  const char* names[] = {"1", "2", "3", "4", "5", "6", "7"};
  for (int k = 0; k < 7; ++k) {
    const double x0 = first + pitch * k;
    const double a = 0.01 * ((k % 3) - 1), b = 0.01 * (((k + 1) % 3) - 1);
    const std::string n = names[k];
    if (k == 2) {
      add("mid_" + n, quad(x0, -0.15, 0.15, a, b));
      add("down_" + n, quad(x0, -0.42, -0.2, b, a));
    } else if (k == 4) {
      add("wide_" + n, quad(x0, -0.4, 0.4, a, b));
    } else {
      add("up_" + n, quad(x0, 0.05, 0.4, a, b));
      add("down_" + n, quad(x0, -0.4, -0.05, b, a));
    }
  }
  add("goal", Rectangle(first + pitch * 7, -0.4, first + pitch * 7 + 0.56, 0.4));
  terrain.start.left = Eigen::Vector2d(0.4, 0.15);
  terrain.start.right = Eigen::Vector2d(0.4, -0.15);
  terrain.goal = terrain.stones.back().vertices();
  ValidateTerrain(terrain, "<DefaultTerrain>");
  return terrain;
}

}  // namespace terrain_io

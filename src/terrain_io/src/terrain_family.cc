#include "terrain_io/terrain_family.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "generator_util.h"

namespace terrain_io {
namespace {

using Polygon = std::vector<Eigen::Vector2d>;

using internal::Rectangle;
using internal::Uniform01;

double Uniform(std::mt19937_64* rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform01(rng);
}


Polygon RotatedRectangle(const Eigen::Vector2d& c, double w, double h, double angle) {
  const double ca = std::cos(angle), sa = std::sin(angle);
  Polygon p;
  const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (const auto& k : corners) {
    const double sx = 0.5 * w * k[0], sy = 0.5 * h * k[1];
    p.emplace_back(c.x() + ca * sx - sa * sy, c.y() + sa * sx + ca * sy);
  }
  return p;
}

// The largest separation along an edge normal of either polygon (both convex and CCW): a lower
// bound of their distance (negative when they overlap), exact unless the closest features are two
// vertices.
double SeparatingGap(const Polygon& p, const Polygon& q) {
  double best = -std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon& a = pass == 0 ? p : q;
    const Polygon& b = pass == 0 ? q : p;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const Eigen::Vector2d e = a[(i + 1) % a.size()] - a[i];
      const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();  // outward (CCW)
      double max_a = -std::numeric_limits<double>::infinity();
      double min_b = std::numeric_limits<double>::infinity();
      for (const auto& v : a) max_a = std::max(max_a, n.dot(v));
      for (const auto& v : b) min_b = std::min(min_b, n.dot(v));
      best = std::max(best, min_b - max_a);
    }
  }
  return best;
}

bool Clear(const Polygon& p, const std::vector<Polygon>& placed, double clearance) {
  for (const Polygon& q : placed) {
    if (SeparatingGap(p, q) < clearance) return false;
  }
  return true;
}

Polygon Scaled(const Polygon& p, const Eigen::Vector2d& c, double s) {
  Polygon out;
  for (const auto& v : p) out.push_back(c + s * (v - c));
  return out;
}

Polygon MirroredY(const Polygon& p) {
  Polygon out;
  for (auto it = p.rbegin(); it != p.rend(); ++it) out.emplace_back(it->x(), -it->y());
  return out;  // reversed, so still CCW
}

constexpr double kPlatformX0 = -0.45, kPlatformX1 = 0.25, kPlatformHalfY = 0.45;
constexpr double kPlatformLength = kPlatformX1 - kPlatformX0;

}  // namespace

TerrainFamilyParameters FamilyParameters(TerrainFamily family) {
  TerrainFamilyParameters p;  // kField
  switch (family) {
    case TerrainFamily::kField:
      break;
    case TerrainFamily::kNarrow:
      p.pitch = 0.34;
      p.min_side = 0.14;
      p.max_side = 0.22;
      break;
    case TerrainFamily::kWide:
      p.rows = 4;
      p.cols = 6;
      p.pitch = 0.5;
      p.min_side = 0.3;
      p.max_side = 0.5;
      break;
    case TerrainFamily::kSymmetric:
      p.cols = 4;
      p.max_rotation = 0.0;
      p.mirror = true;
      break;
    case TerrainFamily::kHeights:
      p.max_abs_height = 0.1;
      break;
  }
  return p;
}

std::string FamilyName(TerrainFamily family) {
  switch (family) {
    case TerrainFamily::kField: return "field";
    case TerrainFamily::kNarrow: return "narrow";
    case TerrainFamily::kWide: return "wide";
    case TerrainFamily::kSymmetric: return "symmetric";
    case TerrainFamily::kHeights: return "heights";
  }
  return "?";
}

std::optional<TerrainFamily> ParseFamilyName(const std::string& name) {
  for (TerrainFamily f : AllFamilies()) {
    if (FamilyName(f) == name) return f;
  }
  return std::nullopt;
}

std::vector<TerrainFamily> AllFamilies() {
  return {TerrainFamily::kField, TerrainFamily::kNarrow, TerrainFamily::kWide,
          TerrainFamily::kSymmetric, TerrainFamily::kHeights};
}

TerrainFamilyOptions ScaledFieldOptions(int stones, std::uint64_t seed) {
  if (stones < 5 || stones > 85000) {
    throw std::invalid_argument("ScaledFieldOptions: stones = " + std::to_string(stones) +
                                " must be in [5, 85000]");
  }
  const double n = (stones - 2) / 0.85;
  TerrainFamilyOptions o;
  o.family = TerrainFamily::kField;
  o.seed = seed;
  o.rows = std::max(3, static_cast<int>(std::lround(std::sqrt(n / 2.0))));
  o.cols = std::max(2, static_cast<int>(std::ceil(n / o.rows)));
  return o;
}

Terrain GenerateFamilyTerrain(const TerrainFamilyOptions& options) {
  TerrainFamilyParameters p = FamilyParameters(options.family);
  if (options.rows < 0 || options.rows > 1000 || options.cols < 0 || options.cols > 1000) {
    throw std::invalid_argument("TerrainFamilyOptions: rows = " + std::to_string(options.rows) +
                                ", cols = " + std::to_string(options.cols) +
                                " must each be in [0, 1000] (0: the family's)");
  }
  if (options.rows > 0) p.rows = options.rows;
  if (options.cols > 0) p.cols = options.cols;
  if (static_cast<long long>(p.rows) * p.cols > 100000) {
    throw std::invalid_argument("TerrainFamilyOptions: rows * cols must be <= 100000");
  }
  std::mt19937_64 rng(options.seed * 0x9e3779b97f4a7c15ULL + static_cast<int>(options.family));

  const double grid_x0 = kPlatformX1 + p.platform_gap;
  const double grid_x1 = grid_x0 + p.cols * p.pitch;
  const double goal_x0 = grid_x1 + p.platform_gap;
  const Polygon start_platform = Rectangle(kPlatformX0, -kPlatformHalfY, kPlatformX1,
                                           kPlatformHalfY);
  const Polygon goal_platform = Rectangle(goal_x0, -kPlatformHalfY, goal_x0 + kPlatformLength,
                                          kPlatformHalfY);
  std::vector<Polygon> placed{start_platform, goal_platform};
  struct GridStone {
    Polygon polygon;
    double z;
  };
  std::vector<GridStone> stones;
  const double row_offset = 0.5 * (p.rows - 1);
  const int half_rows = p.mirror ? (p.rows + 1) / 2 : p.rows;  // rows drawn; the rest mirror

  // Tries to place polygon (shrinking it if it crowds an earlier stone); returns success.
  auto fit = [&](Polygon* poly, const Eigen::Vector2d& c, double side_min, bool mirrored) {
    for (double s = 1.0; s * side_min >= 0.5 * p.min_side - 1e-12; s *= 0.9) {
      Polygon candidate = Scaled(*poly, c, s);
      if (!Clear(candidate, placed, p.min_clearance)) continue;
      if (mirrored) {
        // The mirror image must clear the polygon itself and everything placed.
        const Polygon m = MirroredY(candidate);
        if (SeparatingGap(candidate, m) < p.min_clearance) continue;
        if (!Clear(m, placed, p.min_clearance)) continue;
      }
      *poly = std::move(candidate);
      return true;
    }
    return false;
  };

  for (int c = 0; c < p.cols; ++c) {
    std::vector<GridStone> column;
    for (int r = 0; r < half_rows; ++r) {
      // Every cell draws the same six numbers, so one range does not shift another's stream.
      const double u_missing = Uniform01(&rng);
      const double w = Uniform(&rng, p.min_side, p.max_side);
      const double h = Uniform(&rng, p.min_side, p.max_side);
      const double angle = Uniform(&rng, -p.max_rotation, p.max_rotation);
      const double jx = Uniform(&rng, -p.jitter, p.jitter);
      double jy = Uniform(&rng, -p.jitter, p.jitter);
      const double z = Uniform(&rng, -p.max_abs_height, p.max_abs_height);
      if (u_missing < p.missing) continue;
      const bool on_axis = p.mirror && 2 * r == p.rows - 1;  // the middle row of a mirror field
      if (on_axis) jy = 0.0;
      const Eigen::Vector2d centre(grid_x0 + (c + 0.5) * p.pitch + jx,
                                   (r - row_offset) * p.pitch + jy);
      Polygon poly = RotatedRectangle(centre, w, h, p.mirror ? 0.0 : angle);
      const bool mirrored = p.mirror && !on_axis;
      if (!fit(&poly, centre, std::min(w, h), mirrored)) continue;
      placed.push_back(poly);
      if (mirrored) placed.push_back(MirroredY(poly));
      column.push_back({poly, z});
      if (mirrored) column.push_back({MirroredY(poly), z});
    }
    // Names go from -y to +y within a column.
    std::sort(column.begin(), column.end(), [](const GridStone& a, const GridStone& b) {
      double ya = 0, yb = 0;
      for (const auto& v : a.polygon) ya += v.y();
      for (const auto& v : b.polygon) yb += v.y();
      return ya < yb;
    });
    for (auto& s : column) stones.push_back(std::move(s));
  }

  Terrain terrain;
  terrain.stones.emplace_back("start", start_platform, 0.0);
  for (std::size_t i = 0; i < stones.size(); ++i) {
    terrain.stones.emplace_back("s" + std::to_string(i), std::move(stones[i].polygon),
                                stones[i].z);
  }
  terrain.stones.emplace_back("goal", goal_platform, 0.0);
  terrain.start.left = Eigen::Vector2d(0.2, 0.2);
  terrain.start.right = Eigen::Vector2d(0.2, -0.2);
  terrain.goal = goal_platform;
  ValidateTerrain(terrain, "<GenerateFamilyTerrain " + FamilyName(options.family) + ">");
  return terrain;
}

std::string CourseName(CourseShape shape) {
  switch (shape) {
    case CourseShape::kL: return "L";
    case CourseShape::kS: return "S";
    case CourseShape::kU: return "U";
  }
  return "?";
}

std::optional<CourseShape> ParseCourseName(const std::string& name) {
  for (CourseShape c : {CourseShape::kL, CourseShape::kS, CourseShape::kU}) {
    if (CourseName(c) == name) return c;
  }
  return std::nullopt;
}

Terrain GenerateCourseTerrain(const CourseOptions& options) {
  if (!(options.radius >= 0.5 && options.radius <= 10.0)) {
    throw std::invalid_argument("CourseOptions: radius = " + std::to_string(options.radius) +
                                " must be in [0.5, 10] m");
  }
  const TerrainFamilyParameters p = FamilyParameters(options.family);
  const double R = options.radius;
  // The centreline as pieces: (length, curvature), curvature +-1/R for arcs, 0 for straights.
  std::vector<std::pair<double, double>> pieces;
  const double quarter = 0.5 * M_PI * R;
  switch (options.shape) {
    case CourseShape::kL: pieces = {{0.8, 0.0}, {quarter, 1.0 / R}, {0.8, 0.0}}; break;
    case CourseShape::kS: pieces = {{0.5, 0.0}, {quarter, 1.0 / R}, {quarter, -1.0 / R}, {0.5, 0.0}}; break;
    case CourseShape::kU: pieces = {{0.8, 0.0}, {2.0 * quarter, 1.0 / R}, {0.8, 0.0}}; break;
  }
  // A whole number of cells between the platforms: the last straight is shortened by what is
  // left over, so the goal platform lies platform_gap past the last cell. (Left in, the leftover,
  // up to a pitch, widened the gap to the goal: 0.21 m more on the L, beyond the 0.4 m step on
  // most L courses.)
  {
    double length = 0.0;
    for (const auto& piece : pieces) length += piece.first;
    const double cells = std::floor((length - 2.0 * p.platform_gap) / p.pitch + 1e-9);
    const double leftover = length - 2.0 * p.platform_gap - cells * p.pitch;
    pieces.back().first -= std::max(0.0, leftover);  // the last piece is a straight >= 0.5 m
  }
  // Sampled by exact integration of each piece (straight: a segment; arc: a circle).
  struct Pose {
    Eigen::Vector2d x;
    double heading;
    double s;
  };
  std::vector<Pose> samples{{Eigen::Vector2d(kPlatformX1, 0.0), 0.0, 0.0}};
  for (const auto& [length, kappa] : pieces) {
    const Pose start = samples.back();
    const int n = std::max(1, static_cast<int>(std::ceil(length / 0.01)));
    for (int i = 1; i <= n; ++i) {
      const double l = length * i / n;
      Pose q;
      q.s = start.s + l;
      q.heading = start.heading + kappa * l;
      if (kappa == 0.0) {
        q.x = start.x + l * Eigen::Vector2d(std::cos(start.heading), std::sin(start.heading));
      } else {
        const double r = 1.0 / kappa;  // signed radius
        q.x = start.x + r * Eigen::Vector2d(std::sin(q.heading) - std::sin(start.heading),
                                            -std::cos(q.heading) + std::cos(start.heading));
      }
      samples.push_back(q);
    }
  }
  const double total = samples.back().s;
  // The pose at arc length s (linear between samples; the heading likewise).
  auto pose_at = [&](double s) {
    auto it = std::lower_bound(samples.begin(), samples.end(), s,
                               [](const Pose& a, double v) { return a.s < v; });
    if (it == samples.begin()) return *it;
    if (it == samples.end()) return samples.back();
    const Pose& b = *it;
    const Pose& a = *(it - 1);
    const double f = (s - a.s) / std::max(1e-12, b.s - a.s);
    return Pose{a.x + f * (b.x - a.x), a.heading + f * (b.heading - a.heading), s};
  };
  // A rectangle `along` x `across` whose near edge's middle is at `x`, along `heading`.
  auto platform = [](const Eigen::Vector2d& x, double heading, double along, double across) {
    const Eigen::Vector2d t(std::cos(heading), std::sin(heading)), n(-t.y(), t.x());
    return Polygon{x - 0.5 * across * n, x + along * t - 0.5 * across * n,
                   x + along * t + 0.5 * across * n, x + 0.5 * across * n};
  };
  const Polygon start_platform = Rectangle(kPlatformX0, -kPlatformHalfY, kPlatformX1, kPlatformHalfY);
  const Pose end = samples.back();
  const Polygon goal_platform = platform(end.x, end.heading, kPlatformLength, 2.0 * kPlatformHalfY);
  std::vector<Polygon> placed{start_platform, goal_platform};
  std::vector<Polygon> stones;
  std::mt19937_64 rng(options.seed * 0x9e3779b97f4a7c15ULL + 101 + static_cast<int>(options.shape));
  const double lane_offset = 0.5 * (p.rows - 1);
  for (int c = 0;; ++c) {
    const double sc = p.platform_gap + (c + 0.5) * p.pitch;
    if (sc + 0.5 * p.pitch + p.platform_gap > total + 1e-9) break;
    const Pose q = pose_at(sc);
    const Eigen::Vector2d t(std::cos(q.heading), std::sin(q.heading)), n(-t.y(), t.x());
    for (int r = 0; r < p.rows; ++r) {
      // Every cell draws the same five numbers, so one range does not shift another's stream.
      const double u_missing = Uniform01(&rng);
      const double w = Uniform(&rng, p.min_side, p.max_side);
      const double h = Uniform(&rng, p.min_side, p.max_side);
      const double angle = Uniform(&rng, -p.max_rotation, p.max_rotation);
      const double jt = Uniform(&rng, -p.jitter, p.jitter);
      const double jn = Uniform(&rng, -p.jitter, p.jitter);
      if (u_missing < p.missing) continue;
      const Eigen::Vector2d centre = q.x + ((r - lane_offset) * p.pitch + jn) * n + jt * t;
      const Polygon poly = RotatedRectangle(centre, w, h, q.heading + angle);
      // Shrunk in steps of 10 % while it crowds an earlier stone; left out below half min_side.
      for (double f = 1.0; f * std::min(w, h) >= 0.5 * p.min_side - 1e-12; f *= 0.9) {
        Polygon candidate = Scaled(poly, centre, f);
        if (!Clear(candidate, placed, p.min_clearance)) continue;
        placed.push_back(candidate);
        stones.push_back(std::move(candidate));
        break;
      }
    }
  }
  Terrain terrain;
  terrain.stones.emplace_back("start", start_platform, 0.0);
  for (std::size_t i = 0; i < stones.size(); ++i) {
    terrain.stones.emplace_back("s" + std::to_string(i), std::move(stones[i]), 0.0);
  }
  terrain.stones.emplace_back("goal", goal_platform, 0.0);
  terrain.start.left = Eigen::Vector2d(0.2, 0.2);
  terrain.start.right = Eigen::Vector2d(0.2, -0.2);
  terrain.goal = goal_platform;
  for (const Pose& q : samples) terrain.centerline.push_back(q.x);
  ValidateTerrain(terrain, "<GenerateCourseTerrain " + CourseName(options.shape) + ">");
  return terrain;
}

}  // namespace terrain_io

#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "terrain_io/terrain.h"

namespace terrain_io {

/// The benchmark terrain families (issue "An honest robot"): seeded random stepping-stone courses
/// from stated ranges, so that success rates can be measured on seeds nobody tuned on.
///
/// Every family has the same frame: a start platform of 0.7 x 0.9 m (x in [-0.45, 0.25],
/// y in [-0.45, 0.45]) with the front feet at (0.2, +-0.2); a gap of `platform_gap` to a grid of
/// rows x cols cells of side `pitch` (cell (c, r) centred at x = 0.25 + platform_gap + (c + 0.5)
/// pitch, y = (r - (rows - 1) / 2) pitch); another gap; the goal platform of 0.7 x 0.9 m, which is
/// also the goal region. Each cell holds one rectangle of sides uniform in [min_side, max_side],
/// rotated by a uniform angle in [-max_rotation, max_rotation], its centre moved by a uniform
/// offset in [-jitter, jitter] along x and y, missing with probability `missing`. A rectangle that
/// comes closer than `min_clearance` to an earlier stone or a platform (large stones at a small
/// pitch can) is scaled about its centre in steps of 10 % until it does not; one that would fall
/// below half of min_side is left out. Grid stones have z uniform in [-max_abs_height,
/// max_abs_height]; the platforms are at z = 0.
enum class TerrainFamily {
  kField,      ///< 3 x 5 at pitch 0.42 (above the 0.4 m step): 0.25-0.45 m stones, +-0.25 rad,
               ///< +-5 cm, 15 % missing.
  kNarrow,     ///< 3 x 5 at pitch 0.34: 0.14-0.22 m stones, otherwise as kField.
  kWide,       ///< 4 x 6 at pitch 0.5: 0.3-0.5 m stones, otherwise as kField.
  kSymmetric,  ///< 3 x 4 at pitch 0.42, mirror-symmetric about y = 0 (stones, missing stones,
               ///< start, goal), no rotation; 0.25-0.45 m stones, +-5 cm, 15 % missing.
  kHeights,    ///< kField with z uniform in [-0.1, 0.1] m (2.5-D).
};

/// The ranges of one family (see TerrainFamily). Lengths in m, angles in rad.
struct TerrainFamilyParameters {
  int rows = 3;
  int cols = 5;
  double pitch = 0.42;
  double min_side = 0.25;
  double max_side = 0.45;
  double max_rotation = 0.25;
  double jitter = 0.05;
  double missing = 0.15;
  double max_abs_height = 0.0;
  bool mirror = false;
  double platform_gap = 0.12;
  double min_clearance = 0.02;
};

/// Options of GenerateFamilyTerrain().
struct TerrainFamilyOptions {
  TerrainFamily family = TerrainFamily::kField;
  /// Seed of the std::mt19937_64 stream; the same options give the same terrain on every
  /// platform. Default 0.
  std::uint64_t seed = 0;
  /// Grid size; 0 keeps the family's (the "scaled" fields of the planner benchmarks set them).
  /// In [0, 1000] each, rows * cols <= 100000.
  int rows = 0;
  int cols = 0;
};

/// The family's ranges (rows and cols are its defaults).
[[nodiscard]] TerrainFamilyParameters FamilyParameters(TerrainFamily family);

/// "field", "narrow", "wide", "symmetric", "heights".
[[nodiscard]] std::string FamilyName(TerrainFamily family);
/// The inverse of FamilyName(), or std::nullopt for an unknown name.
[[nodiscard]] std::optional<TerrainFamily> ParseFamilyName(const std::string& name);
/// Every family, in the order of the enum.
[[nodiscard]] std::vector<TerrainFamily> AllFamilies();

/// A terrain of the family (see TerrainFamily). Stones are named "start", "goal" and "s0",
/// "s1", ... column by column, from -y to +y within a column.
/// @throws std::invalid_argument if rows or cols is out of range.
[[nodiscard]] Terrain GenerateFamilyTerrain(const TerrainFamilyOptions& options);

/// rows x cols of the field family whose expected stone count (with 15 % missing, plus the two
/// platforms) is about `stones`: the "scaled" fields (30 ... 480 stones). rows = round(sqrt(n/2))
/// (at least 3), cols = ceil(n / rows), n = (stones - 2) / 0.85.
[[nodiscard]] TerrainFamilyOptions ScaledFieldOptions(int stones, std::uint64_t seed);

/// Courses that turn (issue 16, deliverable 3): the stones of a family laid along a centreline
/// that turns, instead of along +x. The centreline starts at the front edge of the family's start
/// platform, (0.25, 0), heading +x, and is made of straight pieces and circular arcs of radius
/// `radius` (left turns positive):
///   kL: 0.8 m, +90 deg, 0.8 m (ends heading +y);
///   kS: 0.5 m, +90 deg, -90 deg, 0.5 m (ends heading +x, displaced by 2 radius in y);
///   kU: 0.8 m, +180 deg, 0.8 m (ends heading -x, back beside the start, 2 radius away);
/// the last straight shortened to a whole number of cells: the centreline's length is
/// 2 platform_gap + n pitch for the largest such n (L, radius 1, narrow: 0.59 m instead of 0.8;
/// the leftover used to widen the gap to the goal by up to a pitch, beyond the step).
/// Cell c of lane r is centred at arc length s_c = platform_gap + (c + 0.5) pitch along the
/// centreline, (r - (lanes - 1) / 2) pitch to its left, for c = 0 .. n - 1; each cell's stone is drawn as in the family (sides,
/// rotation about the local heading, jitter, missing, clearance; no heights). The goal platform
/// (0.7 m along x 0.9 m across, also the goal region) lies past the end, along the end heading.
enum class CourseShape { kL, kS, kU };

/// "L", "S", "U".
[[nodiscard]] std::string CourseName(CourseShape shape);
/// The inverse of CourseName(), or std::nullopt.
[[nodiscard]] std::optional<CourseShape> ParseCourseName(const std::string& name);

struct CourseOptions {
  CourseShape shape = CourseShape::kL;
  std::uint64_t seed = 0;
  /// The family whose stone ranges (pitch, sides, rotation, jitter, missing, gaps) are used;
  /// its heights and mirror symmetry are not. Default kNarrow (3 lanes at pitch 0.34).
  TerrainFamily family = TerrainFamily::kNarrow;
  double radius = 1.0;  ///< of the turns [m], in [0.5, 10]
};

/// A turning course (see CourseShape). Stones named as in GenerateFamilyTerrain ("start", "s0",
/// ... in the order of the cells along the course, "goal"); Terrain::centerline is the
/// centreline, from the start platform's front edge to the goal platform's near edge, sampled
/// every 1 cm or less: its direction at a point is the course's heading there.
/// @throws std::invalid_argument if radius is out of range.
[[nodiscard]] Terrain GenerateCourseTerrain(const CourseOptions& options);

}  // namespace terrain_io

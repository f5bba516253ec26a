#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "terrain_io/bounding_box.h"
#include "terrain_io/stone.h"

namespace terrain_io {

/// Planar positions of Spot's two FRONT feet, m.
struct FeetPosition {
  Eigen::Vector2d left{Eigen::Vector2d::Zero()};
  Eigen::Vector2d right{Eigen::Vector2d::Zero()};
};

/// A stepping-stone terrain: the stones, where the front feet start and the goal region.
///
/// Invariants (checked by ValidateTerrain(); guaranteed for terrains returned by this library's
/// loaders and generators): at least one stone; stone names unique and valid (StoneNameProblem); both start feet
/// finite and on a stone (FindStone(foot) >= 0); goal a valid convex polygon (see Stone) in CCW
/// order; the centreline, if any, as CheckCenterline() wants it. Stones may share a region only
/// if a caller builds them so; the generators never do.
struct Terrain {
  std::vector<Stone> stones;
  FeetPosition start;
  /// The goal polygon, CCW and convex: the planner must end with both front feet in it.
  std::vector<Eigen::Vector2d> goal;
  /// Optional: the course's centreline, a polyline whose direction at a point is the heading of
  /// travel there (courses that turn, e.g. GenerateCourseTerrain's; issue 16). The planner's
  /// left-right margin and the gait's hind-foot placement follow it where a program passes it on
  /// (footstep_plan, spot_pipeline: PlannerOptions::course). Empty (the default): no course, the
  /// fixed heading of the planner options.
  std::vector<Eigen::Vector2d> centerline;

  /// Index of the first stone containing p (grown by tol), or -1 if there is none.
  [[nodiscard]] int FindStone(const Eigen::Vector2d& p, double tol = 1e-9) const;

  /// The smallest axis-aligned box containing every stone and the goal polygon.
  /// @throws std::invalid_argument if there are no stones.
  [[nodiscard]] BoundingBox2d BoundingBox() const;
};

/// The largest |coordinate| (x, y, z, m) a terrain or stone file may hold: 10^6 m. Larger ones
/// (1e308) overflow the polygon arithmetic.
inline constexpr double kMaxTerrainCoordinate = 1e6;

/// The longest stone name accepted, in bytes. Names are copied into messages, plans and SVGs; a
/// 10 MB name cost 2.2 GB of memory before this limit (issue 15).
inline constexpr std::size_t kMaxStoneNameBytes = 256;

/// The most points a centreline may have: 10^4 (every 1 cm along 100 m). The planner looks up
/// the nearest segment once per stone pair.
inline constexpr std::size_t kMaxCenterlinePoints = 10000;

/// What is wrong with a centreline, or nullopt if it is valid: empty (no course), or 2 to
/// kMaxCenterlinePoints points, every coordinate finite and within kMaxTerrainCoordinate,
/// consecutive points at least 1e-6 m apart. `vertex` is the offending point (-1: the whole
/// line).
struct CenterlineProblem {
  int vertex = -1;
  std::string message;
};
[[nodiscard]] std::optional<CenterlineProblem> CheckCenterline(const std::vector<Eigen::Vector2d>& centerline);

/// The unit direction of the centreline's segment closest to p (the first of equally close ones;
/// zero-length segments skipped): the course's heading at p.
/// @throws std::invalid_argument if the centreline has fewer than 2 points or no segment of
///   positive length.
[[nodiscard]] Eigen::Vector2d CenterlineDirection(const std::vector<Eigen::Vector2d>& centerline,
                                                  const Eigen::Vector2d& p);

/// What is wrong with a stone name, or nullopt if it is valid: not empty, at most
/// kMaxStoneNameBytes bytes, no control character (bytes 0x00-0x1F, 0x7F).
[[nodiscard]] std::optional<std::string> StoneNameProblem(const std::string& name);

/// Checks the Terrain invariants.
/// @param source_name  used as TerrainError::file(), e.g. a file name or "<terrain>".
/// @throws TerrainError naming the offending part by JSON path ("/stones/2/name", "/start/left",
///   "/goal/polygon", "/centerline/3", ...), as the terrain file would spell it.
void ValidateTerrain(const Terrain& terrain, const std::string& source_name = "<terrain>");

/// The conservative terrain: every stone replaced by Stone::Shrunk(margin); stones that vanish
/// are dropped (the others keep their names). Start, goal and centreline are kept as they are.
/// @throws std::invalid_argument if margin is negative or not finite.
/// @throws TerrainError (file "<shrink>") if no stone is left, or if a start foot is no longer on
///   any stone; the message says by how much the foot misses.
[[nodiscard]] Terrain ShrinkTerrain(const Terrain& terrain, double margin);

}  // namespace terrain_io

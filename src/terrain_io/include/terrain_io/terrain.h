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
/// order. Stones may share a region only if a caller builds them so; the generators never do.
struct Terrain {
  std::vector<Stone> stones;
  FeetPosition start;
  /// The goal polygon, CCW and convex: the planner must end with both front feet in it.
  std::vector<Eigen::Vector2d> goal;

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

/// What is wrong with a stone name, or nullopt if it is valid: not empty, at most
/// kMaxStoneNameBytes bytes, no control character (bytes 0x00-0x1F, 0x7F).
[[nodiscard]] std::optional<std::string> StoneNameProblem(const std::string& name);

/// Checks the Terrain invariants.
/// @param source_name  used as TerrainError::file(), e.g. a file name or "<terrain>".
/// @throws TerrainError naming the offending part by JSON path ("/stones/2/name", "/start/left",
///   "/goal/polygon", ...), as the terrain file would spell it.
void ValidateTerrain(const Terrain& terrain, const std::string& source_name = "<terrain>");

/// The conservative terrain: every stone replaced by Stone::Shrunk(margin); stones that vanish
/// are dropped (the others keep their names). Start and goal are kept as they are.
/// @throws std::invalid_argument if margin is negative or not finite.
/// @throws TerrainError (file "<shrink>") if no stone is left, or if a start foot is no longer on
///   any stone; the message says by how much the foot misses.
[[nodiscard]] Terrain ShrinkTerrain(const Terrain& terrain, double margin);

}  // namespace terrain_io

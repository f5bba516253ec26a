#pragma once

#include <string>
#include <vector>

#include "terrain_io/terrain.h"
#include "terrain_io/terrain_error.h"

namespace terrain_io {

// The terrain file format (JSON; other tools read it, so the keys are fixed):
//
//   {
//     "stones": [{"name": "s0", "polygon": [[x, y], ...], "z": 0.0}, ...],
//     "start": {"left": [x, y], "right": [x, y]},
//     "goal": {"polygon": [[x, y], ...]},
//     "centerline": [[x, y], ...]
//   }
//
// "z" is optional (default 0). "centerline" is optional (Terrain::centerline: a course that
// turns; 2 to kMaxCenterlinePoints points, consecutive ones at least 1e-6 m apart; absent: none). Polygons may be given CW or CCW; they are stored CCW. Numbers must
// be finite (JSON has no NaN/Infinity literals; values that overflow a double, such as 1e400, are
// rejected) and coordinates within +-kMaxTerrainCoordinate (10^6 m). Names: unique, 1 to
// kMaxStoneNameBytes (256) bytes, no control characters. Files larger than 64 MiB are refused
// (about 6 x 10^5 stones). Unknown keys are ignored, so other tools may add their own.

/// Reads and validates a terrain file.
/// @throws TerrainError (file = path) if the file cannot be read, is not valid JSON (the message
///   gives the byte offset, line and column), or breaks a rule of the format or of the Terrain
///   invariants; json_path() points at the offending value.
[[nodiscard]] Terrain LoadTerrainFile(const std::string& path);

/// Parses and validates the text of a terrain file, as LoadTerrainFile().
/// @param file_name_for_errors  used as TerrainError::file().
[[nodiscard]] Terrain ParseTerrainJson(const std::string& text,
                                       const std::string& file_name_for_errors);

/// The terrain as JSON text in the format above (one stone per line, numbers with round-trip
/// precision, so ParseTerrainJson(TerrainToJson(t)) reproduces t exactly).
/// @throws TerrainError (file "<terrain>") if terrain breaks the Terrain invariants.
[[nodiscard]] std::string TerrainToJson(const Terrain& terrain);

/// Writes TerrainToJson(terrain) to path atomically: the text goes to a temporary file in the
/// same directory, which is flushed to disk and then renamed over path. On any failure the
/// temporary file is removed and path is left as it was (absent or with its old contents).
/// @throws TerrainError (file = path) if terrain is invalid or the file cannot be written.
void SaveTerrainFile(const Terrain& terrain, const std::string& path);

// Stone files: the "stones" list alone, {"stones": [...]}, e.g. stones extracted from a map that
// has no start or goal yet (octomap_to_terrain without --start-left). A full terrain file is also
// a valid stone file (its other keys are ignored).

/// Parses the "stones" list of a stone file or a terrain file with the same rules as
/// ParseTerrainJson() (polygons, z, unique non-empty names, at least one stone); "start" and
/// "goal" are neither required nor read.
/// @throws TerrainError (file = file_name_for_errors) naming the JSON path of the problem.
[[nodiscard]] std::vector<Stone> ParseStonesJson(const std::string& text,
                                                 const std::string& file_name_for_errors);

/// Reads a stone file or a terrain file, as ParseStonesJson().
/// @throws TerrainError (file = path) if the file cannot be read or is not valid.
[[nodiscard]] std::vector<Stone> LoadStonesFile(const std::string& path);

/// {"stones": [...]} with one stone per line, in the format of TerrainToJson().
/// @throws TerrainError (file "<stones>") if there is no stone or a name is empty or repeated.
[[nodiscard]] std::string StonesToJson(const std::vector<Stone>& stones);

/// Writes StonesToJson(stones) to path atomically (as SaveTerrainFile()).
/// @throws TerrainError (file = path) if the stones are invalid or the file cannot be written.
void SaveStonesFile(const std::vector<Stone>& stones, const std::string& path);

}  // namespace terrain_io

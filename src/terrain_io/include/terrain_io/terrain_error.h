#pragma once

#include <stdexcept>
#include <string>

namespace terrain_io {

/// A problem with a terrain: a file that cannot be read or written, is not valid JSON, or does
/// not describe a valid terrain; or an in-memory Terrain that breaks the Terrain invariants.
///
/// what() is "FILE: JSON_PATH: PROBLEM", e.g.
///   "terrain.json: /stones/3/polygon/2: polygon is not convex: reflex vertex 2 (0.5, 0.1)".
/// If the problem concerns the whole document (unreadable file), json_path() is empty and what()
/// is "FILE: PROBLEM".
class TerrainError final : public std::runtime_error {
 public:
  /// @param file  the file name, or a description such as "<terrain>" for in-memory terrains.
  /// @param json_path  an RFC 6901 JSON pointer such as "/stones/3/polygon/2", or "".
  /// @param problem  a human-readable description.
  TerrainError(std::string file, std::string json_path, std::string problem);

  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& json_path() const { return json_path_; }
  [[nodiscard]] const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string json_path_;
  std::string problem_;
};

}  // namespace terrain_io

#pragma once

// terrain_io's file access: spot_io's writer and reader with TerrainError. Not installed.

#include <cstddef>
#include <string>

namespace terrain_io::internal {

/// The largest terrain or stone file read (spot_io's default, 64 MiB: about 6 x 10^5 stones).
inline constexpr std::size_t kMaxTerrainFileBytes = std::size_t{64} << 20;
/// The largest OctoMap file read: 50 M nodes (the node limit of octomap_io) of an .ot file with
/// colour take 400 MB.
inline constexpr std::size_t kMaxOctomapFileBytes = std::size_t{512} << 20;

/// spot_io::WriteFileAtomically(): a temporary file in the same folder, checked writes, fsync,
/// rename; on failure path is left as it was.
/// @throws TerrainError (file = path) naming the failed step and errno text.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

/// spot_io::ReadFile() of at most max_bytes.
/// @param what  the kind of file for messages, e.g. "terrain file" ("cannot open terrain file: ...").
/// @throws TerrainError (file = path) if path is a directory, cannot be opened or read, or is
///   larger than max_bytes.
[[nodiscard]] std::string ReadWholeFile(const std::string& path, const std::string& what,
                                        std::size_t max_bytes = kMaxTerrainFileBytes);

}  // namespace terrain_io::internal

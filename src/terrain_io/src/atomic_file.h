#pragma once

// Internal file helpers shared by the terrain file and the OctoMap writer/reader. Not installed.

#include <string>

namespace terrain_io::internal {

/// Writes bytes to path atomically: they go to a temporary file "path.tmp-XXXXXX" in the same
/// directory, which is made 0644, flushed to disk and renamed over path. On any failure the
/// temporary file is removed and path is left as it was (absent or with its old contents).
/// @throws TerrainError (file = path) naming the failed system call and errno text.
void WriteFileAtomically(const std::string& path, const std::string& bytes);

/// Reads the whole file.
/// @param what  the kind of file for messages, e.g. "terrain file" ("cannot open terrain file: ...").
/// @throws TerrainError (file = path) if path is a directory or cannot be opened or read.
[[nodiscard]] std::string ReadWholeFile(const std::string& path, const std::string& what);

}  // namespace terrain_io::internal

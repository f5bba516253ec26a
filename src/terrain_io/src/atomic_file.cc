#include "atomic_file.h"

#include "spot_io/file.h"
#include "terrain_io/terrain_error.h"

namespace terrain_io::internal {

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  try {
    spot_io::WriteFileAtomically(path, bytes);
  } catch (const spot_io::IoError& e) {
    throw TerrainError(e.file(), "", e.problem());
  }
}

std::string ReadWholeFile(const std::string& path, const std::string& what,
                          std::size_t max_bytes) {
  try {
    return spot_io::ReadFile(path, what, max_bytes);
  } catch (const spot_io::IoError& e) {
    throw TerrainError(e.file(), "", e.problem());
  }
}

}  // namespace terrain_io::internal

// libFuzzer target: the OctoMap reader (both formats) and, when a map is read, the whole stone
// extraction. Any outcome other than a result or a TerrainError is a bug (libFuzzer reports
// uncaught exceptions, crashes, sanitizer findings, timeouts and memory blow-ups).
#include <cstddef>
#include <cstdint>
#include <string>

#include "terrain_io/octomap_io.h"
#include "terrain_io/stone_extraction.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  terrain_io::OctomapReadOptions options;
  options.max_nodes = 1'000'000;  // Keep one input's memory bounded (libFuzzer's rss limit).
  options.max_cells = 4'000'000;
  try {
    const terrain_io::OctomapHeightMap map =
        terrain_io::ParseOctomapHeightMap(bytes, "<fuzz>", options);
    terrain_io::CheckHeightMap(map.height_map);
    (void)terrain_io::ExtractStones(map.height_map, {}, "<fuzz>");
  } catch (const terrain_io::TerrainError&) {
    // A clean rejection.
  }
  return 0;
}

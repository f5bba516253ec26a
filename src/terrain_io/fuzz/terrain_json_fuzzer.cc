// libFuzzer target: the terrain JSON reader (full terrains and stone files). Whatever parses must
// survive a write/read round trip unchanged.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "terrain_io/terrain_file.h"

namespace {

void Require(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const terrain_io::Terrain t = terrain_io::ParseTerrainJson(text, "<fuzz>");
    const terrain_io::Terrain again =
        terrain_io::ParseTerrainJson(terrain_io::TerrainToJson(t), "<fuzz2>");
    Require(again.stones.size() == t.stones.size() && again.goal == t.goal &&
            again.start.left == t.start.left && again.start.right == t.start.right);
    for (std::size_t i = 0; i < t.stones.size(); ++i) {
      Require(again.stones[i].vertices() == t.stones[i].vertices() &&
              again.stones[i].z() == t.stones[i].z() &&
              again.stones[i].name() == t.stones[i].name());
    }
  } catch (const terrain_io::TerrainError&) {
  }
  try {
    const auto stones = terrain_io::ParseStonesJson(text, "<fuzz>");
    const auto again = terrain_io::ParseStonesJson(terrain_io::StonesToJson(stones), "<fuzz2>");
    Require(again.size() == stones.size());
    for (std::size_t i = 0; i < stones.size(); ++i) {
      Require(again[i].vertices() == stones[i].vertices() && again[i].z() == stones[i].z());
    }
  } catch (const terrain_io::TerrainError&) {
  }
  return 0;
}

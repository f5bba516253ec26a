#pragma once
// The small flat terrain of the tests: 2 x 4 stones of 0.3 m, 0.06 m gaps.
#include <terrain_io/terrain_generator.h>

namespace spot_pipeline_test {

inline terrain_io::Terrain SmallGrid() {
  terrain_io::GridTerrainOptions g;
  g.rows = 2;
  g.cols = 4;
  g.stone_size = 0.3;
  g.gap = 0.06;
  return terrain_io::GenerateGridTerrain(g);
}

}  // namespace spot_pipeline_test

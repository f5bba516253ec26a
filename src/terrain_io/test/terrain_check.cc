// Test helper: loads a terrain file; exit code 0 iff it is a valid terrain.
#include <iostream>

#include "terrain_io/terrain_file.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: terrain_check FILE\n";
    return 2;
  }
  try {
    const terrain_io::Terrain terrain = terrain_io::LoadTerrainFile(argv[1]);
    std::cout << argv[1] << ": " << terrain.stones.size() << " stones\n";
  } catch (const terrain_io::TerrainError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}

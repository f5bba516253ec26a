// Test helper: loads a terrain file (or, with --stones, a stone file); exit code 0 iff it is valid.
#include <iostream>
#include <string>

#include "terrain_io/terrain_file.h"

int main(int argc, char** argv) {
  const bool stones = argc == 3 && std::string(argv[1]) == "--stones";
  if (argc != 2 && !stones) {
    std::cerr << "usage: terrain_check [--stones] FILE\n";
    return 2;
  }
  const char* path = argv[argc - 1];
  try {
    const std::size_t n = stones ? terrain_io::LoadStonesFile(path).size()
                                 : terrain_io::LoadTerrainFile(path).stones.size();
    std::cout << path << ": " << n << " stones\n";
  } catch (const terrain_io::TerrainError& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}

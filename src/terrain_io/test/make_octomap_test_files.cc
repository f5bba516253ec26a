// Test helper: writes the OctoMap files of the CLI tests (and the fuzz seed corpus) into DIR.
//   valid.bt / valid.ot   a 2.5-D grid terrain with rotated stones, 2 cm (terrain in valid.json)
//   truncated.bt          valid.bt cut in the middle of the tree data
//   corrupted.bt          valid.bt with its tree data overwritten by 0xff bytes
//   trailing.bt           valid.bt with garbage appended
//   empty.bt              a header with "size 0"
//   free_only.bt          only free voxels
//   steep.bt              a 50 degree ramp: no walkable region
//   specks.bt             isolated voxels: every region smaller than a foot
//   not_octomap.bt        a text file
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

#include <octomap/OcTree.h>

#include "octomap_test_utilities.h"
#include "terrain_io/octomap_io.h"
#include "terrain_io/terrain_file.h"
#include "terrain_io/terrain_generator.h"

namespace fs = std::filesystem;
using terrain_io::test::BinaryFileBytes;
using terrain_io::test::WriteBytes;

std::string ReadAll(const fs::path& p) {
  std::FILE* f = std::fopen(p.c_str(), "rb");
  std::string s;
  char buffer[4096];
  std::size_t n = 0;
  while (f && (n = std::fread(buffer, 1, sizeof(buffer), f)) > 0) s.append(buffer, n);
  if (f) std::fclose(f);
  return s;
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_octomap_test_files DIR\n";
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  terrain_io::GridTerrainOptions g;
  g.rows = 3;
  g.cols = 5;
  g.stone_size = 0.4;
  g.gap = 0.1;
  g.max_rotation_deg = 20;
  g.max_height = 0.15;
  g.seed = 4;
  const terrain_io::Terrain t = terrain_io::GenerateGridTerrain(g);
  terrain_io::SaveTerrainFile(t, (dir / "valid.json").string());
  (void)terrain_io::WriteStonesOctomap(t.stones, {}, (dir / "valid.bt").string());
  (void)terrain_io::WriteStonesOctomap(t.stones, {}, (dir / "valid.ot").string());
  const std::string valid = ReadAll(dir / "valid.bt");
  const std::size_t data = valid.find("data\n") + 5;
  WriteBytes((dir / "truncated.bt").string(), valid.substr(0, data + (valid.size() - data) / 2));
  std::string corrupted = valid;
  for (std::size_t i = data; i < corrupted.size(); ++i) corrupted[i] = '\xff';
  WriteBytes((dir / "corrupted.bt").string(), corrupted);
  WriteBytes((dir / "trailing.bt").string(), valid + "garbage");
  WriteBytes((dir / "empty.bt").string(),
             "# Octomap OcTree binary file\nid OcTree\nsize 0\nres 0.02\ndata\n");
  octomap::OcTree free_only(0.02);
  for (int x = 0; x < 20; ++x) free_only.updateNode(octomap::point3d(x * 0.02f, 0.01f, 0.01f), false);
  WriteBytes((dir / "free_only.bt").string(), BinaryFileBytes(&free_only));
  octomap::OcTree steep(0.02);
  for (int x = 0; x < 30; ++x)
    for (int y = 0; y < 30; ++y)
      steep.updateNode(octomap::point3d((x + 0.5f) * 0.02f, (y + 0.5f) * 0.02f,
                                        static_cast<float>(x * 0.02 * std::tan(50 * M_PI / 180) + 0.01)),
                       true);
  WriteBytes((dir / "steep.bt").string(), BinaryFileBytes(&steep));
  octomap::OcTree specks(0.02);
  for (int x = 0; x < 30; x += 3)
    for (int y = 0; y < 30; y += 3) specks.updateNode(octomap::point3d(x * 0.02f + 0.01f, y * 0.02f + 0.01f, 0.01f), true);
  WriteBytes((dir / "specks.bt").string(), BinaryFileBytes(&specks));
  WriteBytes((dir / "not_octomap.bt").string(), "this is not an octomap\n");
  std::cout << "make_octomap_test_files: wrote the test files to " << dir.string() << "\n";
  return 0;
}

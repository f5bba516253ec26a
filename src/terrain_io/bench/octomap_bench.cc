// terrain_io_octomap_bench: the speed check of the OctoMap -> stones pipeline.
//
//   terrain_io_octomap_bench [--reps 5] [--size 10] [--resolution 0.02] [--scene out.bt]
//
// Builds a size x size m scene of rotated stones at different heights (a grid terrain with
// 0.45 m cells, 0.1 m gaps, rotations up to 30 deg, heights in [0, 0.3] m, noise 3 mm),
// writes it as a .bt file, then times `reps` runs of the whole pipeline from the file:
// read + check + OctoMap tree, height map, segmentation, outlines, convex decomposition and
// shrinking. Prints every stage's median and minimum, and whether the median total is <= 1 s.
// Exit code 0 if it is, 1 if it is not, 2 on bad arguments.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "spot_io/stats.h"
#include "terrain_io/octomap_io.h"
#include "terrain_io/stone_extraction.h"
#include "terrain_io/terrain_generator.h"

namespace {

using spot_io::Median;

}  // namespace

int main(int argc, char** argv) {
  int reps = 5;
  double size = 10.0, resolution = 0.02;
  std::string scene = (std::filesystem::temp_directory_path() / "terrain_io_bench_scene.bt").string();
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "usage: terrain_io_octomap_bench [--reps N] [--size M] [--resolution R] [--scene F.bt]\n";
      return 2;
    }
    const std::string v = argv[++i];
    if (a == "--reps") {
      reps = std::max(1, std::atoi(v.c_str()));
    } else if (a == "--size") {
      size = std::atof(v.c_str());
    } else if (a == "--resolution") {
      resolution = std::atof(v.c_str());
    } else if (a == "--scene") {
      scene = v;
    } else {
      std::cerr << "unknown argument " << a << "\n";
      return 2;
    }
  }
  terrain_io::GridTerrainOptions grid;
  grid.stone_size = 0.45;
  grid.gap = 0.1;
  const double pitch = grid.stone_size + grid.gap;
  // At least size x size m of stones (the scene adds a 0.1 m border).
  grid.cols = std::max(2, static_cast<int>(std::ceil(size / pitch)));
  grid.rows = grid.cols;
  grid.max_rotation_deg = 30;
  grid.size_jitter = 0.2;
  grid.max_height = 0.3;
  grid.seed = 7;
  const terrain_io::Terrain terrain = terrain_io::GenerateGridTerrain(grid);
  terrain_io::OctomapWriteOptions write;
  write.resolution = resolution;
  write.noise_stddev = 0.003;
  const terrain_io::OctomapWriteStats ws = terrain_io::WriteStonesOctomap(terrain.stones, write, scene);
  std::printf("scene: %d x %d stones (%.2f m x %.2f m) at %.3f m -> %s: %llu nodes, %llu bytes "
              "(built in %.0f ms)\n",
              grid.cols, grid.rows, grid.cols * pitch, grid.rows * pitch, resolution,
              scene.c_str(), static_cast<unsigned long long>(ws.num_nodes),
              static_cast<unsigned long long>(ws.bytes), ws.build_ms + ws.write_ms);

  std::vector<double> read, height, seg, outline, decomp, total;
  terrain_io::StoneExtraction last;
  terrain_io::OctomapHeightMap last_map;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    terrain_io::OctomapHeightMap map = terrain_io::ReadOctomapHeightMap(scene);
    terrain_io::StoneExtraction e = terrain_io::ExtractStones(map.height_map);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    read.push_back(map.read_ms);
    height.push_back(map.height_map_ms);
    seg.push_back(e.stats.segmentation_ms);
    outline.push_back(e.stats.outline_ms);
    decomp.push_back(e.stats.decomposition_ms);
    total.push_back(ms);
    last = std::move(e);
    last_map = std::move(map);
  }
  std::printf("map: %d x %d cells, %zu surface; %zu regions, %zu pieces, %zu stones (of %zu "
              "generated)\n",
              last_map.height_map.nx, last_map.height_map.ny, last.stats.surface_cells,
              last.stats.segmentation.regions, last.stats.pieces, last.stats.stones,
              terrain.stones.size());
  auto row = [](const char* name, const std::vector<double>& v) {
    std::printf("  %-34s median %8.1f ms   min %8.1f ms\n", name, Median(v),
                *std::min_element(v.begin(), v.end()));
  };
  std::printf("%d runs:\n", reps);
  row("read + check + OctoMap tree", read);
  row("height map", height);
  row("segmentation (slopes, regions)", seg);
  row("outlines", outline);
  row("convex decomposition + shrink", decomp);
  row("total (file -> stones)", total);
  const bool ok = Median(total) <= 1000.0;
  std::printf("%s: median total %.1f ms %s 1000 ms\n", ok ? "PASS" : "FAIL", Median(total),
              ok ? "<=" : ">");
  return ok ? 0 : 1;
}

// terrain_to_octomap: rasterizes a terrain (or stone) file into an OctoMap, for tests and demos.
//
//   terrain_to_octomap --terrain T.json --out scene.bt|scene.ot [--resolution 0.02] [--noise 0]
//       [--seed 0] [--floor-depth 0] [--prism-depth 0.1] [--border 0.1] [--no-free-space]
//
// Every stone becomes a solid prism of voxels up to its z, from a common base prism-depth below
// the lowest stone, or down to a floor floor-depth below the lowest stone (--floor-depth > 0).
// The space above the scene is marked free unless --no-free-space. --noise adds Gaussian noise
// (standard deviation in m) to every column's surface height.
//
// Exit codes: 0 success, 1 internal error, 2 bad input (command line, an unreadable or invalid
// terrain file, an option out of range, a scene whose estimated memory exceeds
// terrain_io::kMaxOctomapWriteBytes (2 GiB: e.g. --resolution 0.001 over more than a few square
// metres), an --out that cannot be written: checked before any work). The output is written
// atomically: on failure nothing is left behind.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "spot_io/file.h"
#include "terrain_io/octomap_io.h"
#include "terrain_io/terrain_file.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr char kName[] = "terrain_to_octomap";

std::string Format(double x, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, x);
  return buffer;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Rasterize a terrain file into an OctoMap (.bt or .ot)."};
  std::string terrain_path, out_path;
  terrain_io::OctomapWriteOptions options;
  bool no_free_space = false;
  app.add_option("--terrain", terrain_path, "Input terrain or stone file (JSON)")->required();
  app.add_option("--out", out_path, "Output OctoMap file, .bt (binary) or .ot (full)")
      ->required();
  app.add_option("--resolution", options.resolution, "Voxel size, m, in [0.001, 1]")
      ->capture_default_str();
  app.add_option("--noise", options.noise_stddev,
                 "Standard deviation of Gaussian noise on the surface heights, m (>= 0)")
      ->capture_default_str();
  app.add_option("--seed", options.seed, "Seed of the noise (>= 0)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--floor-depth", options.floor_depth,
                 "A floor this far below the lowest stone, m (0: no floor)")
      ->capture_default_str();
  app.add_option("--prism-depth", options.prism_depth,
                 "Without a floor: prisms start this far below the lowest stone, m (> 0)")
      ->capture_default_str();
  app.add_option("--border", options.border,
                 "The scene covers the stones' bounding box grown by this, m (>= 0)")
      ->capture_default_str();
  app.add_flag("--no-free-space", no_free_space, "Do not mark the space above the scene free");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  options.free_space = !no_free_space;
  if (!EndsWith(out_path, ".bt") && !EndsWith(out_path, ".ot")) {
    std::cerr << kName << ": bad input: --out " << out_path << " must end in .bt or .ot\n";
    return kExitBadInput;
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<terrain_io::Stone> stones;
  try {
    spot_io::CheckOutputs({{"--out", out_path}}, {{"--terrain", terrain_path}});
    stones = terrain_io::LoadStonesFile(terrain_path);
    (void)terrain_io::EstimateOctomapWriteBytes(stones, options);  // the options and extent
  } catch (const spot_io::IoError& e) {
    std::cerr << kName << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const terrain_io::TerrainError& e) {
    std::cerr << kName << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << kName << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  }
  double z_lo = stones.front().z(), z_hi = z_lo;
  for (const terrain_io::Stone& s : stones) {
    z_lo = std::min(z_lo, s.z());
    z_hi = std::max(z_hi, s.z());
  }
  std::cout << kName << ": read " << terrain_path << ": " << stones.size() << " stones, z in ["
            << Format(z_lo) << ", " << Format(z_hi) << "] m\n";
  try {
    const terrain_io::OctomapWriteStats s =
        terrain_io::WriteStonesOctomap(stones, options, out_path);
    const double total =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << kName << ": wrote " << out_path << ": "
              << (s.format == terrain_io::OctomapFormat::kBinary ? "binary (.bt)" : "full (.ot)")
              << ", resolution " << options.resolution << " m, " << s.stone_columns
              << " stone columns, " << s.occupied_voxels << " occupied and " << s.free_voxels
              << " free voxels set, " << s.num_nodes << " nodes (" << s.num_leaves
              << " leaves) after pruning, " << s.bytes << " bytes\n";
    std::cout << kName << ": time: build " << Format(s.build_ms, 1) << " ms, write "
              << Format(s.write_ms, 1) << " ms, total " << Format(total, 1) << " ms\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << kName << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const terrain_io::TerrainError& e) {
    std::cerr << kName << ": cannot write the output: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << kName << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

// octomap_to_terrain: stepping stones from an OctoMap (.bt or .ot).
//
//   octomap_to_terrain --in scene.bt --out terrain.json [--margin 0.06] [--max-step 0.05]
//       [--max-slope 25] [--min-area 0.0025] [--min-region-area 0.005] [--min-z Z] [--max-z Z]
//       [--concavity-cells 1.5] [--start-left x,y --start-right x,y --goal x0,y0,x1,y1]
//
// The map's top surface becomes a height map, which is segmented into flat walkable regions;
// each region's outline is decomposed into convex pieces, shrunk by the margin. With the start
// and goal flags it writes a terrain file (docs/formats.md), without them a stone file
// {"stones": [...]}.
//
// Exit codes: 0 success, 1 internal error, 2 bad input (command line, an option out of range, a
// missing, corrupted, truncated or empty map, no walkable region, no stone left, a start foot
// off the stones, an --out that cannot be written: options and --out are checked before the map
// is read). The output is written atomically: on failure nothing is left behind.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "spot_io/file.h"
#include "terrain_io/octomap_io.h"
#include "terrain_io/stone_extraction.h"
#include "terrain_io/terrain.h"
#include "terrain_io/terrain_file.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;
constexpr char kName[] = "octomap_to_terrain";

std::string Format(double x, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, x);
  return buffer;
}

// "x,y" or "x0,y0,x1,y1" -> numbers; throws std::invalid_argument.
std::vector<double> ParseNumbers(const std::string& flag, const std::string& text,
                                 std::size_t count) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && item[used] == ' ') ++used;
    if (item.empty() || used != item.size() || !std::isfinite(v)) {
      throw std::invalid_argument(flag + " \"" + text + "\": \"" + item +
                                  "\" is not a finite number");
    }
    values.push_back(v);
  }
  if (values.size() != count) {
    throw std::invalid_argument(flag + " \"" + text + "\": expected " + std::to_string(count) +
                                " comma-separated numbers, got " +
                                std::to_string(values.size()));
  }
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Extract convex stepping stones from an OctoMap (.bt/.ot) and write a terrain "
               "file (with --start-left/--start-right/--goal) or a stone file."};
  std::string in_path, out_path, start_left, start_right, goal;
  terrain_io::OctomapReadOptions read_options;
  terrain_io::StoneExtractionOptions options;
  app.add_option("--in", in_path, "Input OctoMap file (.bt or .ot)")->required();
  app.add_option("--out", out_path, "Output terrain / stone file (JSON); written atomically")
      ->required();
  app.add_option("--margin", options.margin, "Safety margin every stone is shrunk by, m (>= 0)")
      ->capture_default_str();
  app.add_option("--max-step", options.segmentation.max_step,
                 "Largest height step between neighbouring cells of a region, m (> 0)")
      ->capture_default_str();
  app.add_option("--max-deviation", options.segmentation.max_deviation,
                 "Largest distance of a cell from its region's mean height, m (> 0)")
      ->capture_default_str();
  app.add_option("--max-slope", options.segmentation.max_slope_deg,
                 "Steepest walkable slope, degrees, in [0, 90)")
      ->capture_default_str();
  app.add_option("--min-area", options.min_stone_area,
                 "Stones smaller than this after shrinking are dropped, m^2 (>= 0)")
      ->capture_default_str();
  app.add_option("--min-region-area", options.segmentation.min_region_area,
                 "Regions smaller than this are dropped, m^2 (>= 0)")
      ->capture_default_str();
  app.add_option("--concavity-cells", options.concavity_cells,
                 "Pockets up to this many cells deep are bridged (>= 0)")
      ->capture_default_str();
  app.add_option("--min-z", read_options.min_z,
                 "Ignore occupied voxels whose top is below this z, m (e.g. a floor)");
  app.add_option("--max-z", read_options.max_z,
                 "Ignore occupied voxels whose top is above this z, m (e.g. a ceiling)");
  auto* left = app.add_option("--start-left", start_left, "Start of the left front foot, x,y");
  auto* right = app.add_option("--start-right", start_right, "Start of the right front foot, x,y");
  auto* goal_option = app.add_option("--goal", goal, "Goal rectangle x0,y0,x1,y1");
  left->needs(right)->needs(goal_option);
  right->needs(left)->needs(goal_option);
  goal_option->needs(left)->needs(right);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  const auto t0 = std::chrono::steady_clock::now();
  terrain_io::Terrain terrain;
  terrain_io::StoneExtraction extraction;
  terrain_io::OctomapHeightMap map;
  try {
    spot_io::CheckOutputs({{"--out", out_path}}, {{"--in", in_path}});
    terrain_io::CheckStoneExtractionOptions(options);
    std::optional<terrain_io::FeetPosition> start;
    std::vector<Eigen::Vector2d> goal_polygon;
    if (!start_left.empty()) {
      const std::vector<double> l = ParseNumbers("--start-left", start_left, 2);
      const std::vector<double> r = ParseNumbers("--start-right", start_right, 2);
      const std::vector<double> g = ParseNumbers("--goal", goal, 4);
      start = terrain_io::FeetPosition{Eigen::Vector2d(l[0], l[1]), Eigen::Vector2d(r[0], r[1])};
      const double x0 = std::min(g[0], g[2]), x1 = std::max(g[0], g[2]);
      const double y0 = std::min(g[1], g[3]), y1 = std::max(g[1], g[3]);
      if (!(x1 > x0 && y1 > y0)) {
        throw std::invalid_argument("--goal \"" + goal + "\": the rectangle has no area");
      }
      goal_polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    }
    map = terrain_io::ReadOctomapHeightMap(in_path, read_options);
    const terrain_io::OctomapInfo& info = map.info;
    std::cout << kName << ": read " << in_path << ": "
              << (info.format == terrain_io::OctomapFormat::kBinary ? "binary (.bt)"
                                                                    : "full (.ot)")
              << " " << info.tree_type << ", resolution " << info.resolution << " m, "
              << info.num_nodes << " nodes, " << info.num_leaves << " leaves ("
              << info.num_occupied_leaves << " occupied";
    if (info.num_occupied_leaves_ignored > 0) {
      std::cout << ", " << info.num_occupied_leaves_ignored << " outside the z limits";
    }
    std::cout << ")\n";
    const terrain_io::HeightMap& hm = map.height_map;
    extraction = terrain_io::ExtractStones(hm, options, in_path);
    const terrain_io::StoneExtractionStats& s = extraction.stats;
    std::cout << kName << ": height map " << hm.nx << " x " << hm.ny << " cells: "
              << s.surface_cells << " surface, " << s.free_cells << " free, " << s.unknown_cells
              << " unknown\n";
    std::cout << kName << ": " << s.segmentation.walkable_cells << " walkable cells ("
              << s.segmentation.steep_cells << " steeper than "
              << options.segmentation.max_slope_deg << " deg), " << s.segmentation.regions
              << " regions (" << s.segmentation.regions_dropped_small
              << " smaller than " << options.segmentation.min_region_area << " m^2 dropped)\n";
    double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
    for (const terrain_io::Stone& stone : extraction.stones) {
      z_lo = std::min(z_lo, stone.z());
      z_hi = std::max(z_hi, stone.z());
    }
    std::cout << kName << ": " << s.pieces << " convex pieces (" << s.cuts << " cuts, "
              << s.merges << " merges), " << s.stones << " stones (" << s.pieces_dropped
              << " pieces vanished at margin " << options.margin << " m or were below "
              << options.min_stone_area << " m^2), z in [" << Format(z_lo) << ", "
              << Format(z_hi) << "] m\n";
    if (s.regions_at_piece_limit > 0) {
      std::cout << kName << ": warning: " << s.regions_at_piece_limit
                << " regions reached the limit of " << options.max_pieces_per_region
                << " pieces; " << s.parts_dropped << " parts were dropped\n";
    }
    if (start) {
      terrain.stones = extraction.stones;
      terrain.start = *start;
      terrain.goal = goal_polygon;
      terrain_io::ValidateTerrain(terrain, in_path + " (extracted stones)");
    }
  } catch (const spot_io::IoError& e) {
    std::cerr << kName << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const terrain_io::TerrainError& e) {
    std::cerr << kName << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << kName << ": bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << kName << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }

  try {
    const auto tw = std::chrono::steady_clock::now();
    if (!terrain.stones.empty()) {
      terrain_io::SaveTerrainFile(terrain, out_path);
    } else {
      terrain_io::SaveStonesFile(extraction.stones, out_path);
    }
    const auto t1 = std::chrono::steady_clock::now();
    auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    const terrain_io::StoneExtractionStats& s = extraction.stats;
    std::cout << kName << ": wrote " << out_path << " ("
              << (terrain.stones.empty() ? "stones only" : "terrain with start and goal")
              << ", " << extraction.stones.size() << " stones)\n";
    std::cout << kName << ": time: read " << Format(map.read_ms, 1) << " ms, height map "
              << Format(map.height_map_ms, 1) << " ms, segmentation "
              << Format(s.segmentation_ms, 1) << " ms, outlines " << Format(s.outline_ms, 1)
              << " ms, decomposition " << Format(s.decomposition_ms, 1) << " ms, write "
              << Format(ms(tw, t1), 1) << " ms, total " << Format(ms(t0, t1), 1) << " ms\n";
  } catch (const terrain_io::TerrainError& e) {
    // The stones were validated: the file could not be written.
    std::cerr << kName << ": cannot write the output: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << kName << ": internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

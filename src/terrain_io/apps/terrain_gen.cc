// terrain_gen: writes a stepping-stone terrain file (see terrain_io/terrain_file.h).
//
//   terrain_gen --out T.json [--kind grid|symmetric|default] [--rows 3] [--cols 6]
//               [--family field|narrow|wide|symmetric|heights (replaces --kind; --seed, and
//                --rows/--cols to scale it)]
//               [--course L|S|U (a course that turns, GenerateCourseTerrain: narrow stones along
//                a centreline, written into the file as "centerline"; replaces --kind; --seed)]
//               [--stone-size 0.4] [--gap 0.15] [--rotation-deg 0] [--jitter 0] [--missing 0]
//               [--seed 0] [--shrink 0] [--heights 0]
//
// Exit codes: 0 success, 1 internal error, 2 bad input (command-line syntax, an option value out
// of range, an output that cannot be written: checked before any work, and a failed write). The
// output file is written atomically: on failure nothing is left behind.

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "spot_io/file.h"
#include "terrain_io/terrain_family.h"
#include "terrain_io/terrain_file.h"
#include "terrain_io/terrain_generator.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

std::string Format(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3f", x);
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Generate a stepping-stone terrain file for the spot-gcs footstep planner."};
  std::string out;
  std::string kind = "grid";
  terrain_io::GridTerrainOptions options;
  app.add_option("--out", out, "Output terrain file (JSON); written atomically")->required();
  app.add_option("--kind", kind, "Terrain kind")
      ->check(CLI::IsMember({"grid", "symmetric", "default"}))
      ->capture_default_str();
  app.add_option("--rows", options.rows, "grid: rows along y (>= 1)")->capture_default_str();
  app.add_option("--cols", options.cols, "grid: columns along x (>= 2)")->capture_default_str();
  app.add_option("--stone-size", options.stone_size, "grid: stone cell size, m (> 0)")
      ->capture_default_str();
  app.add_option("--gap", options.gap, "grid: gap between cells, m (>= 0)")
      ->capture_default_str();
  app.add_option("--rotation-deg", options.max_rotation_deg,
                 "grid: max random rotation of a stone, degrees, in [0, 90]")
      ->capture_default_str();
  app.add_option("--jitter", options.size_jitter, "grid: random size reduction, in [0, 1)")
      ->capture_default_str();
  app.add_option("--missing", options.missing_probability,
                 "grid: probability that an inner stone is missing, in [0, 1]")
      ->capture_default_str();
  app.add_option("--seed", options.seed, "grid: random seed (>= 0)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--heights", options.max_height,
                 "grid: 2.5-D, every stone's z uniform in [0, heights], m (>= 0)")
      ->capture_default_str();
  std::string family;
  app.add_option("--family", family,
                 "A benchmark family (terrain_io/terrain_family.h) instead of --kind; uses --seed, "
                 "and --rows/--cols if given")
      ->check(CLI::IsMember({"field", "narrow", "wide", "symmetric", "heights"}));
  std::string course;
  app.add_option("--course", course,
                 "A course that turns (terrain_io::GenerateCourseTerrain: L, S or U; narrow stones "
                 "along a centreline, which the file keeps as \"centerline\") instead of --kind; "
                 "uses --seed")
      ->check(CLI::IsMember({"L", "S", "U"}));
  double shrink = 0.0;
  app.add_option("--shrink", shrink, "Shrink every stone by this margin, m (>= 0)")
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // Prints help or the error message.
    return code == 0 ? kExitOk : kExitBadInput;
  }

  terrain_io::Terrain terrain;
  try {
    spot_io::CheckOutputs({{"--out", out}});
    if (!course.empty()) {
      if (app.count("--kind") > 0 || !family.empty()) {
        throw std::invalid_argument("--course excludes --kind and --family");
      }
      if (app.count("--rows") > 0 || app.count("--cols") > 0) {
        throw std::invalid_argument("--course takes no --rows/--cols (a course has its own length)");
      }
      terrain_io::CourseOptions co;
      co.shape = *terrain_io::ParseCourseName(course);
      co.seed = options.seed;
      terrain = terrain_io::GenerateCourseTerrain(co);
      if (!(std::isfinite(shrink) && shrink >= 0)) {
        throw std::invalid_argument("--shrink must be finite and >= 0");
      }
      if (shrink > 0) terrain = terrain_io::ShrinkTerrain(terrain, shrink);
      kind = "course " + course;
    } else if (!family.empty()) {
      if (app.count("--kind") > 0) throw std::invalid_argument("--family and --kind exclude each other");
      terrain_io::TerrainFamilyOptions fo;
      fo.family = *terrain_io::ParseFamilyName(family);
      fo.seed = options.seed;
      fo.rows = app.count("--rows") > 0 ? options.rows : 0;
      fo.cols = app.count("--cols") > 0 ? options.cols : 0;
      if (app.count("--rows") > 0 && options.rows < 1) throw std::invalid_argument("--rows must be >= 1");
      if (app.count("--cols") > 0 && options.cols < 2) throw std::invalid_argument("--cols must be >= 2");
      terrain = terrain_io::GenerateFamilyTerrain(fo);
      if (!(std::isfinite(shrink) && shrink >= 0)) {
        throw std::invalid_argument("--shrink must be finite and >= 0");
      }
      if (shrink > 0) terrain = terrain_io::ShrinkTerrain(terrain, shrink);
      kind = "family " + family;
    } else if (kind == "grid") {
      options.shrink = shrink;
      terrain = terrain_io::GenerateGridTerrain(options);
    } else {
      terrain = kind == "symmetric" ? terrain_io::SymmetricTerrain() : terrain_io::DefaultTerrain();
      if (!(std::isfinite(shrink) && shrink >= 0)) {
        throw std::invalid_argument("--shrink must be finite and >= 0");
      }
      if (shrink > 0) terrain = terrain_io::ShrinkTerrain(terrain, shrink);
    }
  } catch (const spot_io::IoError& e) {
    std::cerr << "terrain_gen: bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "terrain_gen: bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const terrain_io::TerrainError& e) {
    // ShrinkTerrain() left a start foot off every stone: the --shrink value is too large.
    std::cerr << "terrain_gen: bad input: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "terrain_gen: internal error: " << e.what() << "\n";
    return kExitInternal;
  }

  try {
    terrain_io::SaveTerrainFile(terrain, out);
    const terrain_io::BoundingBox2d box = terrain.BoundingBox();
    std::cout << "terrain_gen: wrote " << out << ": kind " << kind << ", "
              << terrain.stones.size() << " stones, bounding box [" << Format(box.min.x())
              << ", " << Format(box.min.y()) << "] .. [" << Format(box.max.x()) << ", "
              << Format(box.max.y()) << "]\n";
  } catch (const terrain_io::TerrainError& e) {
    // The terrain is valid (generated and checked): the file could not be written.
    std::cerr << "terrain_gen: cannot write the output: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "terrain_gen: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitOk;
}

// Round trip: terrain -> WriteStonesOctomap (2 cm) -> ReadOctomapHeightMap -> ExtractStones.
// The extracted stones must lie inside the original stones, at their heights (within one voxel),
// and their union must cover >= 90 % of the original stones shrunk by the same margin. Every
// test prints the IoU of each original stone's shrunk area with the stones extracted on it.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "geometry_test_utilities.h"
#include "terrain_io/octomap_io.h"
#include "terrain_io/region_outline.h"
#include "terrain_io/stone_extraction.h"
#include "terrain_io/terrain_generator.h"
#include "test_utilities.h"

namespace terrain_io {
namespace {

namespace fs = std::filesystem;

struct RoundTripReport {
  double coverage{0.0};  // Covered / total shrunk area.
  double min_iou{1.0};
  std::size_t stones{0};
};

RoundTripReport RoundTrip(const std::string& name, const std::vector<Stone>& original,
                          const OctomapWriteOptions& write, const OctomapReadOptions& read = {},
                          const StoneExtractionOptions& extract = {}) {
  const fs::path dir = fs::path(::testing::TempDir()) / "terrain_io_round_trip";
  fs::create_directories(dir);
  const std::string path = (dir / (name + (name.find("ot") == 0 ? ".ot" : ".bt"))).string();
  (void)WriteStonesOctomap(original, write, path);
  const OctomapHeightMap map = ReadOctomapHeightMap(path, read);
  const StoneExtraction e = ExtractStones(map.height_map, extract, path);
  RoundTripReport report;
  report.stones = e.stones.size();
  std::vector<std::vector<std::vector<Eigen::Vector2d>>> on(original.size());
  for (const Stone& s : e.stones) {
    int host = -1;
    for (std::size_t i = 0; i < original.size() && host < 0; ++i) {
      bool inside = true;
      for (const Eigen::Vector2d& v : s.vertices()) inside = inside && original[i].Contains(v, 1e-9);
      if (inside) host = static_cast<int>(i);
    }
    EXPECT_GE(host, 0) << name << ": extracted stone " << s.name() << " at "
                       << s.Centroid().transpose() << " is not inside an original stone";
    if (host < 0) continue;
    EXPECT_LE(std::abs(s.z() - original[host].z()), write.resolution + 1e-9)
        << name << ": " << s.name() << " z " << s.z() << " vs " << original[host].z();
    on[host].push_back(s.vertices());
  }
  double covered = 0, total = 0;
  std::string line = name + " IoU per stone:";
  for (std::size_t i = 0; i < original.size(); ++i) {
    const std::optional<Stone> shrunk = original[i].Shrunk(extract.margin);
    if (!shrunk) continue;
    const PolygonWithHoles target = test::FromStone(*shrunk);
    const double inter = on[i].empty() ? 0.0 : test::IntersectionArea(on[i], target);
    const double uni = (on[i].empty() ? 0.0 : test::UnionArea(on[i])) + shrunk->Area() - inter;
    const double iou = inter / uni;
    report.min_iou = std::min(report.min_iou, iou);
    covered += inter;
    total += shrunk->Area();
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), " %.3f", iou);
    line += buffer;
  }
  report.coverage = covered / total;
  std::printf("%s\n%s: %zu original stones, %zu extracted, coverage %.4f, min IoU %.3f\n",
              line.c_str(), name.c_str(), original.size(), report.stones, report.coverage,
              report.min_iou);
  return report;
}

void ExpectGood(const RoundTripReport& r, double min_iou = 0.75) {
  EXPECT_GE(r.coverage, 0.90);
  EXPECT_GE(r.min_iou, min_iou);
}

GTEST_TEST(RoundTripTest, AxisAlignedGrid) {
  ExpectGood(RoundTrip("grid", GenerateGridTerrain({}).stones, {}));
}

GTEST_TEST(RoundTripTest, RotatedAndJitteredStones) {
  GridTerrainOptions g;
  g.rows = 4;
  g.cols = 6;
  g.max_rotation_deg = 45;
  g.size_jitter = 0.3;
  g.seed = 3;
  ExpectGood(RoundTrip("rotated", GenerateGridTerrain(g).stones, {}));
  g.max_rotation_deg = 90;
  g.seed = 4;
  g.gap = 0.1;
  ExpectGood(RoundTrip("rotated90", GenerateGridTerrain(g).stones, {}));
}

GTEST_TEST(RoundTripTest, StonesAtDifferentHeights) {
  GridTerrainOptions g;
  g.rows = 3;
  g.cols = 6;
  g.max_rotation_deg = 30;
  g.max_height = 0.4;
  g.seed = 9;
  ExpectGood(RoundTrip("heights", GenerateGridTerrain(g).stones, {}));
  // Touching stones (no gap) at heights 0, 0.1, 0.2, ...: separated by the height steps alone.
  g.gap = 0;
  g.max_rotation_deg = 0;
  g.max_height = 0;
  Terrain t = GenerateGridTerrain(g);
  std::vector<Stone> steps;
  for (std::size_t i = 0; i < t.stones.size(); ++i) {
    steps.emplace_back(t.stones[i].name(), t.stones[i].vertices(), 0.1 * static_cast<double>(i % 4));
  }
  const RoundTripReport r = RoundTrip("touching", steps, {});
  ExpectGood(r);
  EXPECT_EQ(r.stones, steps.size());
}

GTEST_TEST(RoundTripTest, IrregularBuiltInTerrains) {
  ExpectGood(RoundTrip("default", DefaultTerrain().stones, {}));
  ExpectGood(RoundTrip("symmetric", SymmetricTerrain().stones, {}));
}

GTEST_TEST(RoundTripTest, NoiseFullFormatAndFloor) {
  GridTerrainOptions g;
  g.rows = 3;
  g.cols = 5;
  g.max_rotation_deg = 20;
  g.max_height = 0.2;
  g.seed = 21;
  const std::vector<Stone> stones = GenerateGridTerrain(g).stones;
  OctomapWriteOptions w;
  w.noise_stddev = 0.005;
  w.seed = 2;
  ExpectGood(RoundTrip("noise", stones, w));
  ExpectGood(RoundTrip("ot_format", stones, {}));
  // A floor 1 m below: ignored with min_z, the stones come out as before.
  w = {};
  w.floor_depth = 1.0;
  OctomapReadOptions r;
  r.min_z = -0.5;
  ExpectGood(RoundTrip("floor", stones, w, r));
  // Without min_z the floor is a walkable region with the stones as holes: it comes out as
  // stones at the floor's height, none of them overlapping a stone's footprint.
  const fs::path dir = fs::path(::testing::TempDir()) / "terrain_io_round_trip";
  const std::string path = (dir / "floor_kept.bt").string();
  (void)WriteStonesOctomap(stones, w, path);
  const StoneExtraction e = ExtractStones(ReadOctomapHeightMap(path).height_map, {}, path);
  int floor = 0;
  for (const Stone& s : e.stones) {
    if (std::abs(s.z() - (-1.0)) > 0.021) continue;
    ++floor;
    for (const Stone& o : stones) EXPECT_FALSE(test::InteriorsOverlap(s, o)) << s.name();
  }
  EXPECT_GT(floor, 4);
  EXPECT_GT(e.stats.cuts, 0);
}

GTEST_TEST(StoneExtractionTest, EveryStoneIsValidAndInsideItsRegion) {
  GridTerrainOptions g;
  g.rows = 3;
  g.cols = 4;
  g.max_rotation_deg = 40;
  g.seed = 5;
  const fs::path dir = fs::path(::testing::TempDir()) / "terrain_io_round_trip";
  fs::create_directories(dir);
  const std::string path = (dir / "inside.bt").string();
  (void)WriteStonesOctomap(GenerateGridTerrain(g).stones, {}, path);
  const HeightMap map = ReadOctomapHeightMap(path).height_map;
  StoneExtractionOptions o;
  const StoneExtraction e = ExtractStones(map, o, path);
  ASSERT_EQ(e.stones.size(), e.stone_region.size());
  for (std::size_t i = 0; i < e.stones.size(); ++i) {
    const Stone& s = e.stones[i];
    EXPECT_GE(s.Area(), o.min_stone_area);
    EXPECT_EQ(s.z(), e.segmentation.regions[e.stone_region[i]].mean_height);
    // Every vertex is at least margin - concavity / 2 >= margin - 0.75 cells inside the outline.
    const PolygonWithHoles outline = RegionOutline(map, e.segmentation, e.stone_region[i]);
    for (const Eigen::Vector2d& v : s.vertices()) {
      EXPECT_TRUE(test::InPolygon(outline, v));
      for (double a = 0; a < 2 * M_PI; a += M_PI / 8) {
        const Eigen::Vector2d q =
            v + (o.margin - 0.75 * map.resolution - 1e-9) * Eigen::Vector2d(std::cos(a), std::sin(a));
        EXPECT_TRUE(test::InPolygon(outline, q)) << s.name();
      }
    }
  }
  EXPECT_EQ(e.stats.stones, e.stones.size());
  EXPECT_EQ(e.stats.surface_cells, map.CountCells(CellState::kSurface));
}

GTEST_TEST(StoneExtractionTest, NoWalkableRegionAndNoStoneLeft) {
  // A 50 degree ramp: every cell is too steep.
  HeightMap steep = MakeUnknownHeightMap(0.02, Eigen::Vector2d::Zero(), 30, 30);
  for (std::size_t i = 0; i < steep.num_cells(); ++i) {
    steep.state[i] = CellState::kSurface;
    steep.height[i] = 0.02 * static_cast<double>(i % 30) * std::tan(50 * M_PI / 180);
  }
  try {
    (void)ExtractStones(steep, {}, "steep.bt");
    ADD_FAILURE();
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.file(), "steep.bt");
    EXPECT_CONTAINS(e.what(), "no walkable region: 900 surface cells, 900 steeper than 25 deg");
  }
  // Specks: single cells, all smaller than a foot.
  HeightMap specks = MakeUnknownHeightMap(0.02, Eigen::Vector2d::Zero(), 20, 20);
  for (int y = 0; y < 20; y += 2)
    for (int x = 0; x < 20; x += 2) {
      specks.state[specks.index(x, y)] = CellState::kSurface;
      specks.height[specks.index(x, y)] = 0;
    }
  try {
    (void)ExtractStones(specks, {}, "specks.bt");
    ADD_FAILURE();
  } catch (const TerrainError& e) {
    EXPECT_CONTAINS(e.what(), "the largest flat region has 0.0004 m^2 < min_region_area");
  }
  // A 10 x 10 cm patch: a region, but nothing survives a 6 cm margin.
  HeightMap patch = MakeUnknownHeightMap(0.02, Eigen::Vector2d::Zero(), 5, 5);
  std::fill(patch.state.begin(), patch.state.end(), CellState::kSurface);
  std::fill(patch.height.begin(), patch.height.end(), 0.0);
  try {
    (void)ExtractStones(patch, {}, "patch.bt");
    ADD_FAILURE();
  } catch (const TerrainError& e) {
    EXPECT_CONTAINS(e.what(), "no stone left");
  }
  StoneExtractionOptions small;
  small.margin = 0.02;
  EXPECT_EQ(ExtractStones(patch, small).stones.size(), 1u);
  small.margin = -1;
  EXPECT_THROW((void)ExtractStones(patch, small), std::invalid_argument);
}

}  // namespace
}  // namespace terrain_io

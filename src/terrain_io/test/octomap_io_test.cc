#include "terrain_io/octomap_io.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/CountingOcTree.h>
#include <octomap/OcTree.h>

#include "octomap_test_utilities.h"
#include "terrain_io/terrain_generator.h"
#include "test_utilities.h"

namespace terrain_io {
namespace {

namespace fs = std::filesystem;
using test::BinaryFileBytes;
using test::SmallBinaryFile;

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("terrain_io_octomap_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Expects ParseOctomapHeightMap(bytes) to throw a TerrainError whose message contains needle.
void ExpectParseError(const std::string& bytes, const std::string& needle,
                      const OctomapReadOptions& options = {}) {
  try {
    (void)ParseOctomapHeightMap(bytes, "scene.bt", options);
    ADD_FAILURE() << "no error; expected one containing \"" << needle << "\"";
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.file(), "scene.bt");
    EXPECT_CONTAINS(e.what(), needle);
  }
}

GTEST_TEST(OctomapReadTest, SmallMapCellsStatesAndHeights) {
  const OctomapHeightMap m = ParseOctomapHeightMap(SmallBinaryFile(), "small.bt");
  EXPECT_EQ(m.info.format, OctomapFormat::kBinary);
  EXPECT_EQ(m.info.tree_type, "OcTree");
  EXPECT_DOUBLE_EQ(m.info.resolution, 0.02);
  const HeightMap& h = m.height_map;
  // The grid spans the occupied voxels only: 10 x 6 cells from the origin.
  ASSERT_EQ(h.nx, 10);
  ASSERT_EQ(h.ny, 6);
  EXPECT_NEAR(h.origin.x(), 0.0, 1e-12);
  EXPECT_NEAR(h.origin.y(), 0.0, 1e-12);
  EXPECT_EQ(h.CountCells(CellState::kSurface), 60u);
  for (std::size_t i = 0; i < h.num_cells(); ++i) EXPECT_NEAR(h.height[i], 0.1, 1e-9);
  EXPECT_NO_THROW(CheckHeightMap(h));
}

GTEST_TEST(OctomapReadTest, UnknownCellsAreKeptApartFromFreeCells) {
  // Occupied voxels at x = 0 and x = 9 (cells 0 and 9); x = 1..4 free above nothing; 5..8
  // unknown.
  octomap::OcTree tree(0.1);
  auto at = [](int x, double z) { return octomap::point3d((x + 0.5f) * 0.1f, 0.05f, static_cast<float>(z)); };
  tree.updateNode(at(0, 0.05), true);
  tree.updateNode(at(9, 0.25), true);
  for (int x = 1; x <= 4; ++x) tree.updateNode(at(x, 0.55), false);
  const HeightMap h = ParseOctomapHeightMap(BinaryFileBytes(&tree), "t.bt").height_map;
  ASSERT_EQ(h.nx, 10);
  ASSERT_EQ(h.ny, 1);
  EXPECT_EQ(h.state[0], CellState::kSurface);
  EXPECT_NEAR(h.height[0], 0.1, 1e-9);
  EXPECT_EQ(h.state[9], CellState::kSurface);
  EXPECT_NEAR(h.height[9], 0.3, 1e-9);
  for (int x = 1; x <= 4; ++x) EXPECT_EQ(h.state[x], CellState::kFree) << x;
  for (int x = 5; x <= 8; ++x) {
    EXPECT_EQ(h.state[x], CellState::kUnknown) << x;
    EXPECT_TRUE(std::isnan(h.height[x]));
  }
}

// The height map must agree with a brute-force top surface computed with OctoMap's own leaf
// iterator (coordinates and sizes), on random trees with pruned (coarse) leaves.
GTEST_TEST(OctomapReadTest, AgreesWithOctomapLeafIterator) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 4; ++trial) {
    const double res = trial % 2 ? 0.05 : 0.02;
    octomap::OcTree tree(res);
    std::uniform_int_distribution<int> xy(-20, 20), z(-6, 6), kind(0, 3);
    for (int i = 0; i < 3000; ++i) {
      const octomap::point3d p((xy(rng) + 0.5) * res, (xy(rng) + 0.5) * res, (z(rng) + 0.5) * res);
      tree.updateNode(p, kind(rng) > 0);
    }
    // Solid blocks that OctoMap prunes into coarse leaves.
    for (int x = 0; x < 16; ++x)
      for (int y = 0; y < 16; ++y)
        for (int k = 0; k < 8; ++k)
          tree.updateNode(octomap::point3d((x + 32.5) * res, (y + 0.5) * res, (k - 16 + 0.5) * res), true);
    const std::string bytes = BinaryFileBytes(&tree);  // Prunes.
    octomap::OcTree reference(res);
    {
      std::istringstream in(bytes);
      ASSERT_TRUE(reference.readBinary(in));
    }
    std::map<std::pair<long, long>, double> top;  // Cell -> top face.
    std::map<std::pair<long, long>, bool> free;
    int coarse = 0;
    for (auto it = reference.begin_leafs(); it != reference.end_leafs(); ++it) {
      const double s = it.getSize();
      const long n = std::lround(s / res);
      if (n > 1) ++coarse;
      const long x0 = std::lround((it.getX() - s / 2) / res), y0 = std::lround((it.getY() - s / 2) / res);
      for (long x = x0; x < x0 + n; ++x) {
        for (long y = y0; y < y0 + n; ++y) {
          if (reference.isNodeOccupied(*it)) {
            const double t = it.getZ() + s / 2;
            auto [entry, inserted] = top.emplace(std::make_pair(x, y), t);
            if (!inserted) entry->second = std::max(entry->second, t);
          } else {
            free[{x, y}] = true;
          }
        }
      }
    }
    EXPECT_GT(coarse, 0);
    const HeightMap h = ParseOctomapHeightMap(bytes, "random.bt").height_map;
    std::size_t surface = 0;
    for (int iy = 0; iy < h.ny; ++iy) {
      for (int ix = 0; ix < h.nx; ++ix) {
        const long x = std::lround(h.origin.x() / res) + ix, y = std::lround(h.origin.y() / res) + iy;
        const std::size_t i = h.index(ix, iy);
        const auto t = top.find({x, y});
        if (t != top.end()) {
          ++surface;
          ASSERT_EQ(h.state[i], CellState::kSurface) << x << " " << y;
          EXPECT_NEAR(h.height[i], t->second, 1e-6);
        } else if (free.count({x, y})) {
          EXPECT_EQ(h.state[i], CellState::kFree);
        } else {
          EXPECT_EQ(h.state[i], CellState::kUnknown);
        }
      }
    }
    EXPECT_EQ(surface, top.size());  // No occupied column outside the grid.
  }
}

GTEST_TEST(OctomapReadTest, MinAndMaxZIgnoreVoxels) {
  octomap::OcTree tree(0.1);
  for (int x = 0; x < 4; ++x) {
    tree.updateNode(octomap::point3d((x + 0.5f) * 0.1f, 0.05f, -0.95f), true);  // Floor, top -0.9.
    if (x < 2) tree.updateNode(octomap::point3d((x + 0.5f) * 0.1f, 0.05f, 0.05f), true);  // Top 0.1.
    tree.updateNode(octomap::point3d((x + 0.5f) * 0.1f, 0.05f, 2.05f), true);  // Ceiling, top 2.1.
  }
  const std::string bytes = BinaryFileBytes(&tree);
  OctomapReadOptions o;
  const HeightMap all = ParseOctomapHeightMap(bytes, "t.bt", o).height_map;
  for (int x = 0; x < 4; ++x) EXPECT_NEAR(all.height[x], 2.1, 1e-9);
  o.max_z = 1.0;
  const HeightMap no_ceiling = ParseOctomapHeightMap(bytes, "t.bt", o).height_map;
  EXPECT_NEAR(no_ceiling.height[0], 0.1, 1e-9);
  EXPECT_NEAR(no_ceiling.height[3], -0.9, 1e-9);
  o.min_z = -0.5;
  const OctomapHeightMap stones_only = ParseOctomapHeightMap(bytes, "t.bt", o);
  ASSERT_EQ(stones_only.height_map.nx, 2);  // The grid covers the kept voxels only.
  EXPECT_NEAR(stones_only.height_map.height[1], 0.1, 1e-9);
  EXPECT_EQ(stones_only.info.num_occupied_leaves_ignored, 8u);
  o.min_z = 3.0;
  o.max_z = 4.0;
  ExpectParseError(bytes, "occupied leaves is within z in [3, 4]", o);
  o.min_z = 1.0;
  o.max_z = 0.0;
  EXPECT_THROW((void)ParseOctomapHeightMap(bytes, "t.bt", o), std::invalid_argument);
}

GTEST_TEST(OctomapReadTest, FullFormatOcTreeAndColorOcTree) {
  octomap::OcTree tree(0.05);
  octomap::ColorOcTree color(0.05);
  for (int x = 0; x < 5; ++x) {
    const octomap::point3d p((x + 0.5f) * 0.05f, 0.025f, x * 0.05f + 0.025f);
    tree.updateNode(p, true);
    color.updateNode(p, true);
    color.setNodeColor(color.coordToKey(p), 10, 20, 30);
  }
  for (const std::string& bytes : {test::FullFileBytes(tree), test::FullFileBytes(color)}) {
    const OctomapHeightMap m = ParseOctomapHeightMap(bytes, "t.ot");
    EXPECT_EQ(m.info.format, OctomapFormat::kFull);
    ASSERT_EQ(m.height_map.nx, 5);
    for (int x = 0; x < 5; ++x) EXPECT_NEAR(m.height_map.height[x], 0.05 * (x + 1), 1e-9);
  }
  octomap::CountingOcTree counting(0.05);
  counting.updateNode(octomap::point3d(0, 0, 0));
  ExpectParseError(test::FullFileBytes(counting), "unsupported octree type");
}

GTEST_TEST(OctomapReadTest, FileErrors) {
  const fs::path dir = TempDir("file_errors");
  try {
    (void)ReadOctomapHeightMap((dir / "missing.bt").string());
    ADD_FAILURE();
  } catch (const TerrainError& e) {
    EXPECT_EQ(e.file(), (dir / "missing.bt").string());
    EXPECT_CONTAINS(e.what(), "cannot open OctoMap file: No such file or directory");
  }
  try {
    (void)ReadOctomapHeightMap(dir.string());
    ADD_FAILURE();
  } catch (const TerrainError& e) {
    EXPECT_CONTAINS(e.what(), "it is a directory");
  }
  test::WriteBytes((dir / "ok.bt").string(), SmallBinaryFile());
  EXPECT_EQ(ReadOctomapHeightMap((dir / "ok.bt").string()).height_map.nx, 10);
}

GTEST_TEST(OctomapReadTest, HeaderErrors) {
  const std::string ok = SmallBinaryFile();
  const std::size_t data = ok.find("data\n") + 5;
  const std::string body = ok.substr(data);
  auto with_header = [&](const std::string& header) { return header + body; };
  ExpectParseError("", "the file is empty");
  ExpectParseError("{\"stones\": []}", "not an OctoMap file");
  ExpectParseError("# Octomap OcTree binary file", "truncated header: nothing after the first line");
  ExpectParseError("# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0.1\n", "no \"data\" line");
  ExpectParseError(with_header("# Octomap OcTree binary file\nsize 3\nres 0.1\ndata\n"), "no \"id\"");
  ExpectParseError(with_header("# Octomap OcTree binary file\nid OcTree\nres 0.1\ndata\n"), "no \"size\"");
  ExpectParseError(with_header("# Octomap OcTree binary file\nid OcTree\nsize 3\ndata\n"), "no \"res\"");
  ExpectParseError(with_header("# Octomap OcTree binary file\nid OcTree\nsize 3\nres abc\ndata\n"),
                   "\"res abc\" is not a finite number");
  ExpectParseError(with_header("# Octomap OcTree binary file\nid OcTree\nsize 3\nres nan\ndata\n"),
                   "is not a finite number");
  ExpectParseError(with_header("# Octomap OcTree binary file\nid OcTree\nsize 3\nres 0\ndata\n"),
                   "out of range");
  ExpectParseError(with_header("# Octomap OcTree binary file\nid OcTree\nsize -3\nres 0.1\ndata\n"),
                   "\"size -3\" is not a node count");
  ExpectParseError(with_header("# Octomap OcTree binary file\nid OcTree\nsize 0\nres 0.1\ndata\n"),
                   "empty map: the octree has no nodes");
  OctomapReadOptions small;
  small.max_nodes = 10;
  ExpectParseError(ok, "more than max_nodes = 10", small);
  // Comments and unknown keywords are skipped, as OctoMap does.
  const std::string header = ok.substr(0, data);
  const std::string commented = "# Octomap OcTree binary file\n# hello\nfoo bar baz\n" +
                                header.substr(header.find("id "));
  EXPECT_EQ(ParseOctomapHeightMap(commented + body, "c.bt").height_map.nx, 10);
}

GTEST_TEST(OctomapReadTest, EveryTruncationIsAnError) {
  octomap::OcTree tree(0.05);
  for (int x = 0; x < 6; ++x) {
    tree.updateNode(octomap::point3d(x * 0.05f + 0.01f, 0.01f, 0.01f), true);
    tree.updateNode(octomap::point3d(x * 0.05f + 0.01f, 0.01f, 0.21f), false);
  }
  const std::string bt = BinaryFileBytes(&tree);
  const std::string ot = test::FullFileBytes(tree);
  for (const std::string* bytes : {&bt, &ot}) {
    EXPECT_NO_THROW((void)ParseOctomapHeightMap(*bytes, "full"));
    for (std::size_t n = 0; n < bytes->size(); ++n) {
      EXPECT_THROW((void)ParseOctomapHeightMap(bytes->substr(0, n), "cut"), TerrainError) << n;
    }
  }
  const std::size_t data = bt.find("data\n") + 5;
  ExpectParseError(bt.substr(0, data + 3), "truncated octree data: the file ends at byte");
  ExpectParseError(bt + "x", "1 unexpected bytes after the octree data");
}

GTEST_TEST(OctomapReadTest, CorruptedTreeData) {
  const std::string ok = SmallBinaryFile();
  const std::size_t data = ok.find("data\n") + 5;
  const std::string header_size_1 =
      "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.02\ndata\n";
  // A root whose children all claim to have children, for ever: must stop at depth 16.
  ExpectParseError(std::string(header_size_1) + std::string(64, '\xff'), "(the voxel level) has children");
  ExpectParseError(header_size_1 + std::string(200, '\xff'), "(the voxel level) has children");
  // An inner node without children.
  ExpectParseError(header_size_1 + std::string("\x03\x00\x00\x00", 4), "an inner node without children");
  // Size mismatch.
  std::string wrong_size = ok;
  wrong_size.replace(wrong_size.find("size "), 5, "size 1");
  ExpectParseError(wrong_size, "the header says");
  // Random byte corruptions: a clean result or a TerrainError, never anything else.
  std::mt19937 rng(1);
  int errors = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string bytes = ok;
    const std::size_t at = data + rng() % (bytes.size() - data);
    bytes[at] = static_cast<char>(rng() & 0xff);
    try {
      (void)ParseOctomapHeightMap(bytes, "flip.bt");
    } catch (const TerrainError&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 0);
}

GTEST_TEST(OctomapReadTest, EmptyAndHugeMaps) {
  octomap::OcTree free_only(0.05);
  free_only.updateNode(octomap::point3d(0.01f, 0.01f, 0.01f), false);
  ExpectParseError(BinaryFileBytes(&free_only), "empty map: the octree has no occupied voxel");
  // A childless root is one occupied leaf covering all of OctoMap's space.
  ExpectParseError("# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.05\ndata\n" +
                       std::string(2, '\0'),
                   "more than max_cells");
}

GTEST_TEST(OctomapWriteTest, BinaryAndFullFilesGiveTheSameHeightMap) {
  GridTerrainOptions g;
  g.rows = 2;
  g.cols = 3;
  g.max_rotation_deg = 30;
  g.max_height = 0.2;
  const Terrain t = GenerateGridTerrain(g);
  const fs::path dir = TempDir("write");
  OctomapWriteOptions o;
  o.resolution = 0.02;
  const OctomapWriteStats bt = WriteStonesOctomap(t.stones, o, (dir / "s.bt").string());
  const OctomapWriteStats ot = WriteStonesOctomap(t.stones, o, (dir / "s.ot").string());
  EXPECT_EQ(bt.format, OctomapFormat::kBinary);
  EXPECT_EQ(ot.format, OctomapFormat::kFull);
  EXPECT_EQ(bt.stone_columns, ot.stone_columns);
  EXPECT_GT(bt.free_voxels, 0u);
  const OctomapHeightMap a = ReadOctomapHeightMap((dir / "s.bt").string());
  const OctomapHeightMap b = ReadOctomapHeightMap((dir / "s.ot").string());
  EXPECT_EQ(b.info.format, OctomapFormat::kFull);
  ASSERT_EQ(a.height_map.nx, b.height_map.nx);
  ASSERT_EQ(a.height_map.ny, b.height_map.ny);
  EXPECT_EQ(a.height_map.state, b.height_map.state);
  std::size_t surface = 0;
  for (std::size_t i = 0; i < a.height_map.num_cells(); ++i) {
    if (a.height_map.state[i] != CellState::kSurface) continue;
    ++surface;
    EXPECT_EQ(a.height_map.height[i], b.height_map.height[i]);
  }
  EXPECT_EQ(surface, bt.stone_columns);
  // The gaps between stones are free, not unknown.
  EXPECT_GT(a.height_map.CountCells(CellState::kFree), 0u);
  EXPECT_EQ(a.height_map.CountCells(CellState::kUnknown), 0u);
  // Every surface cell is on a stone at that stone's height (within half a voxel).
  for (int iy = 0; iy < a.height_map.ny; ++iy) {
    for (int ix = 0; ix < a.height_map.nx; ++ix) {
      const std::size_t i = a.height_map.index(ix, iy);
      if (a.height_map.state[i] != CellState::kSurface) continue;
      const int s = t.FindStone(a.height_map.CellCenter(ix, iy), 1e-9);
      ASSERT_GE(s, 0);
      EXPECT_LE(std::abs(a.height_map.height[i] - t.stones[s].z()), 0.5 * o.resolution + 1e-9);
    }
  }
}

GTEST_TEST(OctomapWriteTest, FloorNoiseAndNoFreeSpace) {
  const std::vector<Stone> stones{Stone("a", {{0, 0}, {0.4, 0}, {0.4, 0.4}, {0, 0.4}}, 0.3)};
  const fs::path dir = TempDir("floor");
  OctomapWriteOptions o;
  o.floor_depth = 1.0;
  o.free_space = false;
  (void)WriteStonesOctomap(stones, o, (dir / "f.bt").string());
  const HeightMap h = ReadOctomapHeightMap((dir / "f.bt").string()).height_map;
  EXPECT_EQ(h.CountCells(CellState::kFree), 0u);
  EXPECT_EQ(h.CountCells(CellState::kUnknown), 0u);  // The floor covers the whole scene.
  std::size_t floor = 0, top = 0;
  for (std::size_t i = 0; i < h.num_cells(); ++i) {
    if (std::abs(h.height[i] - (-0.7)) < 1e-9) ++floor;
    if (std::abs(h.height[i] - 0.3) < 1e-9) ++top;
  }
  EXPECT_EQ(top, 400u);  // 20 x 20 cells of 2 cm.
  EXPECT_EQ(floor + top, h.num_cells());
  o.floor_depth = 0;
  o.noise_stddev = 0.01;
  (void)WriteStonesOctomap(stones, o, (dir / "n.bt").string());
  const HeightMap n = ReadOctomapHeightMap((dir / "n.bt").string()).height_map;
  double sum = 0;
  int count = 0, off = 0;
  for (std::size_t i = 0; i < n.num_cells(); ++i) {
    if (n.state[i] != CellState::kSurface) continue;
    sum += n.height[i];
    ++count;
    if (std::abs(n.height[i] - 0.3) > 1e-9) ++off;
  }
  EXPECT_EQ(count, 400);
  EXPECT_GT(off, 100);  // Noise moved many columns by a voxel ...
  EXPECT_NEAR(sum / count, 0.3, 0.005);  // ... but not the mean.
}

GTEST_TEST(OctomapWriteTest, ErrorsLeaveNoFile) {
  const std::vector<Stone> stones{Stone("a", {{0, 0}, {0.4, 0}, {0.4, 0.4}}, 0.0)};
  const fs::path dir = TempDir("write_errors");
  OctomapWriteOptions o;
  EXPECT_THROW((void)WriteStonesOctomap({}, o, (dir / "x.bt").string()), std::invalid_argument);
  o.resolution = 0;
  EXPECT_THROW((void)WriteStonesOctomap(stones, o, (dir / "x.bt").string()), std::invalid_argument);
  o.resolution = 0.02;
  o.noise_stddev = -1;
  EXPECT_THROW((void)WriteStonesOctomap(stones, o, (dir / "x.bt").string()), std::invalid_argument);
  o.noise_stddev = 0;
  const std::vector<Stone> far{Stone("far", {{1e4, 0}, {1e4 + 1, 0}, {1e4, 1}})};
  EXPECT_THROW((void)WriteStonesOctomap(far, o, (dir / "x.bt").string()), std::invalid_argument);
  EXPECT_THROW((void)WriteStonesOctomap(stones, o, (dir / "no_such_dir" / "x.bt").string()),
               TerrainError);
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace terrain_io

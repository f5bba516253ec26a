#include "terrain_io/octomap_io.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <istream>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <utility>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>
#include <octomap/OcTreeStamped.h>

#include "atomic_file.h"
#include "convex_polygon.h"
#include "option_check.h"
#include "wall_clock.h"

namespace terrain_io {
namespace {

using internal::FormatDouble;

constexpr char kBinaryMagic[] = "# Octomap OcTree binary file";
constexpr char kFullMagic[] = "# Octomap OcTree file";
constexpr int kTreeDepth = 16;                 // OctoMap's fixed tree depth.
constexpr std::int64_t kKeyOffset = 1 << 15;   // Key of the cell whose lower corner is at 0.

using Clock = std::chrono::steady_clock;
using internal::MillisecondsSince;

// An istream over bytes we own elsewhere (no copy of a possibly large buffer).
class MemoryBuffer final : public std::streambuf {
 public:
  MemoryBuffer(const char* begin, const char* end) {
    char* b = const_cast<char*>(begin);  // Only read: std::streambuf wants char*.
    setg(b, b, const_cast<char*>(end));
  }
};

bool IsSpace(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

struct Header {
  OctomapFormat format{OctomapFormat::kBinary};
  std::string id;
  std::uint64_t size{0};
  double resolution{0.0};
  std::size_t data_offset{0};
};

// Parses the text header the way OctoMap's AbstractOcTree::readHeader() does (whitespace
// separated keywords "id", "size", "res", comment lines starting with '#', unknown keywords
// skipped to the end of their line, "data" ending the header at the end of its line), but
// strictly: every value must parse completely and be in range.
class HeaderParser {
 public:
  HeaderParser(const std::string& bytes, const std::string& file) : b_(bytes), file_(file) {}

  Header Parse() {
    if (b_.empty()) Fail("the file is empty (not an OctoMap file)");
    const std::size_t eol = b_.find('\n');
    std::string first = b_.substr(0, eol == std::string::npos ? b_.size() : eol);
    Header h;
    if (first.compare(0, std::strlen(kBinaryMagic), kBinaryMagic) == 0) {
      h.format = OctomapFormat::kBinary;
    } else if (first.compare(0, std::strlen(kFullMagic), kFullMagic) == 0) {
      h.format = OctomapFormat::kFull;
    } else {
      Fail(std::string("not an OctoMap file: the first line must start with \"") + kBinaryMagic +
           "\" (.bt) or \"" + kFullMagic + "\" (.ot)");
    }
    if (eol == std::string::npos) Fail("truncated header: nothing after the first line");
    pos_ = eol + 1;
    bool have_size = false;
    bool have_res = false;
    while (true) {
      SkipSpace();
      if (pos_ >= b_.size()) {
        Fail("truncated header: no \"data\" line (byte " + std::to_string(b_.size()) + ")");
      }
      const std::size_t token_at = pos_;
      const std::string token = Token();
      if (token == "data") {
        SkipLine();
        break;
      }
      if (token[0] == '#') {
        SkipLine();
      } else if (token == "id") {
        h.id = Value("id");
      } else if (token == "res") {
        const std::string value = Value("res");
        char* end = nullptr;
        h.resolution = std::strtod(value.c_str(), &end);
        if (end == value.c_str() || *end != '\0' || !std::isfinite(h.resolution)) {
          Fail("header: \"res " + value + "\" is not a finite number (byte " +
               std::to_string(token_at) + ")");
        }
        if (!(h.resolution >= 1e-4 && h.resolution <= 1e3)) {
          Fail("header: resolution " + FormatDouble(h.resolution) +
               " m is out of range [0.0001, 1000] (byte " + std::to_string(token_at) + ")");
        }
        have_res = true;
      } else if (token == "size") {
        const std::string value = Value("size");
        if (value.empty() || value.size() > 19 ||
            value.find_first_not_of("0123456789") != std::string::npos) {
          Fail("header: \"size " + value + "\" is not a node count (byte " +
               std::to_string(token_at) + ")");
        }
        h.size = std::stoull(value);
        have_size = true;
      } else {
        SkipLine();  // OctoMap skips unknown keywords too.
      }
    }
    h.data_offset = pos_;
    if (h.id.empty()) Fail("header: no \"id\" (tree type)");
    if (h.id == "1") h.id = "OcTree";  // OctoMap's deprecated id.
    if (!have_res) Fail("header: no \"res\" (resolution)");
    if (!have_size) Fail("header: no \"size\" (node count)");
    return h;
  }

 private:
  [[noreturn]] void Fail(const std::string& problem) const { throw TerrainError(file_, "", problem); }
  void SkipSpace() {
    while (pos_ < b_.size() && IsSpace(b_[pos_])) ++pos_;
  }
  void SkipLine() {
    while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
    if (pos_ < b_.size()) ++pos_;
  }
  std::string Token() {
    const std::size_t start = pos_;
    while (pos_ < b_.size() && !IsSpace(b_[pos_])) ++pos_;
    return b_.substr(start, pos_ - start);
  }
  std::string Value(const std::string& key) {
    SkipSpace();
    if (pos_ >= b_.size()) Fail("truncated header: no value after \"" + key + "\"");
    return Token();
  }

  const std::string& b_;
  const std::string& file_;
  std::size_t pos_{0};
};

// Counts of the checked tree structure.
struct TreeCounts {
  std::uint64_t nodes{0};
  std::uint64_t leaves{0};
  std::uint64_t occupied{0};
};

// Checks the tree data of a .bt file: OccupancyOcTreeBase::readBinaryNode() reads per node two
// bytes of 2-bit child codes (bits 2i, 2i+1 of byte i / 4: 10 free leaf, 01 occupied leaf,
// 11 inner node, 00 no child) and then recurses into the inner children in child order.
class BinaryTreeChecker {
 public:
  BinaryTreeChecker(const std::string& b, std::size_t pos, const std::string& file)
      : b_(b), pos_(pos), file_(file) {}

  TreeCounts Check() {
    counts_.nodes = 1;  // The root.
    Node(0);
    return counts_;
  }
  [[nodiscard]] std::size_t end() const { return pos_; }

 private:
  [[noreturn]] void Fail(const std::string& problem) const { throw TerrainError(file_, "", problem); }

  // Reads the record of a node at the given depth (root: 0) and its subtrees.
  void Node(int depth) {
    if (pos_ + 2 > b_.size()) {
      Fail("truncated octree data: the file ends at byte " + std::to_string(b_.size()) +
           " inside the record of a node at depth " + std::to_string(depth) + " (after " +
           std::to_string(counts_.nodes) + " nodes)");
    }
    const std::size_t record = pos_;
    const unsigned char bytes[2] = {static_cast<unsigned char>(b_[pos_]),
                                    static_cast<unsigned char>(b_[pos_ + 1])};
    pos_ += 2;
    bool inner[8] = {false, false, false, false, false, false, false, false};
    int children = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned byte = bytes[i / 4];
      const unsigned lo = (byte >> (2 * (i % 4))) & 1u;
      const unsigned hi = (byte >> (2 * (i % 4) + 1)) & 1u;
      if (lo == 0 && hi == 0) continue;
      ++children;
      ++counts_.nodes;
      if (lo == 1 && hi == 1) {
        if (depth + 1 >= kTreeDepth) {
          Fail("corrupted octree data: a node at depth " + std::to_string(kTreeDepth) +
               " (the voxel level) has children (record at byte " + std::to_string(record) +
               ")");
        }
        inner[i] = true;
      } else {
        ++counts_.leaves;
        if (hi == 1) ++counts_.occupied;
      }
    }
    if (children == 0) {
      if (depth > 0) {
        Fail("corrupted octree data: an inner node without children (record at byte " +
             std::to_string(record) + ")");
      }
      // OctoMap reads a childless root as one occupied leaf covering everything.
      ++counts_.leaves;
      ++counts_.occupied;
    }
    for (int i = 0; i < 8; ++i) {
      if (inner[i]) Node(depth + 1);
    }
  }

  const std::string& b_;
  std::size_t pos_;
  const std::string& file_;
  TreeCounts counts_;
};

// Checks the tree data of a .ot file: OcTreeBaseImpl::readNodesRecurs() reads per node its data
// (float log-odds, plus 3 colour bytes for ColorOcTree or a 4-byte time stamp for OcTreeStamped)
// and a child bit mask, then recurses into the children in order.
class FullTreeChecker {
 public:
  FullTreeChecker(const std::string& b, std::size_t pos, std::size_t extra_bytes,
                  const std::string& file)
      : b_(b), pos_(pos), extra_(extra_bytes), file_(file) {}

  TreeCounts Check() {
    Node(0);
    return counts_;
  }
  [[nodiscard]] std::size_t end() const { return pos_; }

 private:
  [[noreturn]] void Fail(const std::string& problem) const { throw TerrainError(file_, "", problem); }

  void Node(int depth) {
    const std::size_t record = pos_;
    const std::size_t length = sizeof(float) + extra_ + 1;
    if (pos_ + length > b_.size()) {
      Fail("truncated octree data: the file ends at byte " + std::to_string(b_.size()) +
           " inside the record of a node at depth " + std::to_string(depth) + " (after " +
           std::to_string(counts_.nodes) + " nodes)");
    }
    float log_odds = 0.0f;
    std::memcpy(&log_odds, b_.data() + pos_, sizeof(float));
    if (!std::isfinite(log_odds)) {
      Fail("corrupted octree data: a node's log-odds is not finite (record at byte " +
           std::to_string(record) + ")");
    }
    const auto mask = static_cast<unsigned char>(b_[pos_ + sizeof(float) + extra_]);
    pos_ += length;
    ++counts_.nodes;
    if (mask == 0) {
      ++counts_.leaves;
      if (log_odds >= 0.0f) ++counts_.occupied;  // OctoMap's default threshold 0.5.
      return;
    }
    if (depth + 1 > kTreeDepth) {
      Fail("corrupted octree data: a node at depth " + std::to_string(kTreeDepth) +
           " (the voxel level) has children (record at byte " + std::to_string(record) + ")");
    }
    for (int i = 0; i < 8; ++i) {
      if (mask & (1u << i)) Node(depth + 1);
    }
  }

  const std::string& b_;
  std::size_t pos_;
  std::size_t extra_;
  const std::string& file_;
  TreeCounts counts_;
};

// A leaf of the tree in voxel units relative to the cell at the origin: lower corner (x, y, z),
// side `size` voxels.
struct Leaf {
  std::int32_t x, y, z, size;
};

template <class Tree, class Node>
void CollectLeaves(const Tree& tree, const Node* node, int depth, std::int32_t x, std::int32_t y,
                   std::int32_t z, std::vector<Leaf>* occupied, std::vector<Leaf>* free) {
  const std::int32_t size = std::int32_t{1} << (kTreeDepth - depth);
  if (tree.nodeHasChildren(node)) {
    const std::int32_t half = size / 2;
    for (unsigned i = 0; i < 8; ++i) {
      if (!tree.nodeChildExists(node, i)) continue;
      CollectLeaves(tree, tree.getNodeChild(node, i), depth + 1, x + ((i & 1u) ? half : 0),
                    y + ((i & 2u) ? half : 0), z + ((i & 4u) ? half : 0), occupied, free);
    }
    return;
  }
  (tree.isNodeOccupied(node) ? occupied : free)->push_back(Leaf{x, y, z, size});
}

// Keeps one leaf per (size, x, y) footprint among leaves larger than one voxel: the one with the
// largest z (occupied; the top matters) or any (free). This bounds the work of painting the
// leaves into the grid by (number of leaf sizes) x (cells), whatever the file holds.
void DedupeFootprints(std::vector<Leaf>* leaves) {
  auto big = std::partition(leaves->begin(), leaves->end(),
                            [](const Leaf& l) { return l.size == 1; });
  std::sort(big, leaves->end(), [](const Leaf& a, const Leaf& b) {
    if (a.size != b.size) return a.size < b.size;
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.z > b.z;
  });
  auto last = std::unique(big, leaves->end(), [](const Leaf& a, const Leaf& b) {
    return a.size == b.size && a.x == b.x && a.y == b.y;
  });
  leaves->erase(last, leaves->end());
}

template <class Tree>
void ExtractHeightMap(const Tree& tree, const OctomapReadOptions& options,
                      const std::string& file, OctomapHeightMap* out) {
  std::vector<Leaf> occupied;
  std::vector<Leaf> free;
  if (tree.getRoot() != nullptr) {
    CollectLeaves(tree, tree.getRoot(), 0, -static_cast<std::int32_t>(kKeyOffset),
                  -static_cast<std::int32_t>(kKeyOffset), -static_cast<std::int32_t>(kKeyOffset),
                  &occupied, &free);
  }
  const double res = tree.getResolution();
  // Top face (in voxels) of the highest voxel of each occupied leaf inside [min_z, max_z].
  const double eps = 1e-9;
  const double max_top = std::isfinite(options.max_z) ? std::floor(options.max_z / res + eps)
                                                      : std::numeric_limits<double>::infinity();
  const double min_top = std::isfinite(options.min_z) ? std::ceil(options.min_z / res - eps)
                                                      : -std::numeric_limits<double>::infinity();
  std::vector<Leaf> kept;
  kept.reserve(occupied.size());
  for (Leaf leaf : occupied) {
    const double top = std::min<double>(leaf.z + leaf.size, max_top);
    if (top < leaf.z + 1 || top < min_top) {
      ++out->info.num_occupied_leaves_ignored;
      continue;
    }
    leaf.z = static_cast<std::int32_t>(top);  // From here on: z = top face, in voxels.
    kept.push_back(leaf);
  }
  out->info.num_leaves = occupied.size() + free.size();
  out->info.num_occupied_leaves = occupied.size();
  if (kept.empty()) {
    if (occupied.empty()) {
      throw TerrainError(file, "", "empty map: the octree has no occupied voxel (" +
                                       std::to_string(free.size()) + " free leaves)");
    }
    throw TerrainError(file, "", "empty map: none of the " + std::to_string(occupied.size()) +
                                     " occupied leaves is within z in [" +
                                     FormatDouble(options.min_z) + ", " +
                                     FormatDouble(options.max_z) + "]");
  }
  occupied.clear();
  occupied.shrink_to_fit();
  DedupeFootprints(&kept);
  DedupeFootprints(&free);

  std::int64_t x0 = std::numeric_limits<std::int64_t>::max(), y0 = x0;
  std::int64_t x1 = std::numeric_limits<std::int64_t>::min(), y1 = x1;
  for (const Leaf& l : kept) {
    x0 = std::min<std::int64_t>(x0, l.x);
    y0 = std::min<std::int64_t>(y0, l.y);
    x1 = std::max<std::int64_t>(x1, std::int64_t{l.x} + l.size);
    y1 = std::max<std::int64_t>(y1, std::int64_t{l.y} + l.size);
  }
  const std::int64_t nx = x1 - x0, ny = y1 - y0;
  if (static_cast<std::uint64_t>(nx) * static_cast<std::uint64_t>(ny) > options.max_cells) {
    throw TerrainError(file, "", "the occupied voxels span " + std::to_string(nx) + " x " +
                                     std::to_string(ny) + " cells, more than max_cells = " +
                                     std::to_string(options.max_cells));
  }
  std::vector<std::int32_t> top(static_cast<std::size_t>(nx * ny),
                                std::numeric_limits<std::int32_t>::min());
  std::vector<std::uint8_t> seen_free(static_cast<std::size_t>(nx * ny), 0);
  for (const Leaf& l : kept) {
    for (std::int64_t iy = l.y - y0; iy < l.y - y0 + l.size; ++iy) {
      std::int32_t* row = top.data() + iy * nx;
      for (std::int64_t ix = l.x - x0; ix < l.x - x0 + l.size; ++ix) {
        row[ix] = std::max(row[ix], l.z);
      }
    }
  }
  for (const Leaf& l : free) {
    const std::int64_t ax = std::max<std::int64_t>(l.x - x0, 0);
    const std::int64_t bx = std::min<std::int64_t>(l.x - x0 + l.size, nx);
    const std::int64_t ay = std::max<std::int64_t>(l.y - y0, 0);
    const std::int64_t by = std::min<std::int64_t>(l.y - y0 + l.size, ny);
    if (ax >= bx) continue;
    for (std::int64_t iy = ay; iy < by; ++iy) {
      std::fill(seen_free.begin() + iy * nx + ax, seen_free.begin() + iy * nx + bx, 1);
    }
  }
  HeightMap& map = out->height_map;
  map = MakeUnknownHeightMap(res, Eigen::Vector2d(x0 * res, y0 * res), static_cast<int>(nx),
                             static_cast<int>(ny));
  for (std::size_t i = 0; i < top.size(); ++i) {
    if (top[i] != std::numeric_limits<std::int32_t>::min()) {
      map.state[i] = CellState::kSurface;
      map.height[i] = top[i] * res;
    } else if (seen_free[i]) {
      map.state[i] = CellState::kFree;
    }
  }
}

template <class Tree>
void ReadFullTree(const std::string& bytes, const Header& h, const OctomapReadOptions& options,
                  const std::string& file, Clock::time_point t0, OctomapHeightMap* out) {
  Tree tree(h.resolution);
  MemoryBuffer buffer(bytes.data() + h.data_offset, bytes.data() + bytes.size());
  std::istream in(&buffer);
  tree.readData(in);
  if (tree.size() != h.size) {
    throw TerrainError(file, "", "OctoMap read " + std::to_string(tree.size()) +
                                     " nodes, the header says " + std::to_string(h.size));
  }
  out->read_ms = MillisecondsSince(t0);
  const auto t1 = Clock::now();
  ExtractHeightMap(tree, options, file, out);
  out->height_map_ms = MillisecondsSince(t1);
}

void CheckReadOptions(const OctomapReadOptions& o) {
  if (std::isnan(o.min_z) || std::isnan(o.max_z) || o.min_z > o.max_z) {
    throw std::invalid_argument("OctomapReadOptions: need min_z <= max_z, got [" +
                                FormatDouble(o.min_z) + ", " + FormatDouble(o.max_z) + "]");
  }
}

}  // namespace

OctomapHeightMap ParseOctomapHeightMap(const std::string& bytes,
                                       const std::string& file_name_for_errors,
                                       const OctomapReadOptions& options) {
  CheckReadOptions(options);
  const std::string& file = file_name_for_errors;
  const auto t0 = Clock::now();
  const Header h = HeaderParser(bytes, file).Parse();
  OctomapHeightMap out;
  out.info.format = h.format;
  out.info.tree_type = h.id;
  out.info.resolution = h.resolution;
  out.info.num_nodes = h.size;
  if (h.size == 0) throw TerrainError(file, "", "empty map: the octree has no nodes (size 0)");
  if (h.size > options.max_nodes) {
    throw TerrainError(file, "", "the header announces " + std::to_string(h.size) +
                                     " nodes, more than max_nodes = " +
                                     std::to_string(options.max_nodes));
  }
  TreeCounts counts;
  std::size_t end = 0;
  std::size_t extra = 0;
  if (h.format == OctomapFormat::kBinary) {
    BinaryTreeChecker checker(bytes, h.data_offset, file);
    counts = checker.Check();
    end = checker.end();
  } else {
    if (h.id == "OcTree") {
      extra = 0;
    } else if (h.id == "ColorOcTree") {
      extra = 3;
    } else if (h.id == "OcTreeStamped") {
      extra = sizeof(unsigned int);
    } else {
      throw TerrainError(file, "", "unsupported octree type \"" + h.id +
                                       "\" in a .ot file (supported: OcTree, ColorOcTree, "
                                       "OcTreeStamped)");
    }
    FullTreeChecker checker(bytes, h.data_offset, extra, file);
    counts = checker.Check();
    end = checker.end();
  }
  if (counts.nodes != h.size) {
    throw TerrainError(file, "", "corrupted octree: the header says " + std::to_string(h.size) +
                                     " nodes, the data holds " + std::to_string(counts.nodes));
  }
  if (end != bytes.size()) {
    throw TerrainError(file, "", std::to_string(bytes.size() - end) +
                                     " unexpected bytes after the octree data (byte " +
                                     std::to_string(end) + ")");
  }

  if (h.format == OctomapFormat::kBinary) {
    // The 2-bit encoding is the same for every occupancy tree type: read it as an OcTree.
    octomap::OcTree tree(h.resolution);
    MemoryBuffer buffer(bytes.data() + h.data_offset, bytes.data() + bytes.size());
    std::istream in(&buffer);
    tree.readBinaryData(in);
    if (tree.size() != h.size) {
      throw TerrainError(file, "", "OctoMap read " + std::to_string(tree.size()) +
                                       " nodes, the header says " + std::to_string(h.size));
    }
    out.read_ms = MillisecondsSince(t0);
    const auto t1 = Clock::now();
    ExtractHeightMap(tree, options, file, &out);
    out.height_map_ms = MillisecondsSince(t1);
  } else if (h.id == "OcTree") {
    ReadFullTree<octomap::OcTree>(bytes, h, options, file, t0, &out);
  } else if (h.id == "ColorOcTree") {
    ReadFullTree<octomap::ColorOcTree>(bytes, h, options, file, t0, &out);
  } else {
    ReadFullTree<octomap::OcTreeStamped>(bytes, h, options, file, t0, &out);
  }
  return out;
}

OctomapHeightMap ReadOctomapHeightMap(const std::string& path, const OctomapReadOptions& options) {
  CheckReadOptions(options);
  const auto t0 = Clock::now();
  const std::string bytes = internal::ReadWholeFile(path, "OctoMap file", internal::kMaxOctomapFileBytes);
  const double file_ms = MillisecondsSince(t0);
  OctomapHeightMap out = ParseOctomapHeightMap(bytes, path, options);
  out.read_ms += file_ms;
  return out;
}

namespace {


bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

namespace {

// The voxel grid of a scene (voxel v covers [v res, (v + 1) res)): columns ix0 .. ix1 - 1,
// iy0 .. iy1 - 1; prisms from level base, free space up to free_top - 1.
struct SceneGrid {
  std::int64_t ix0, iy0, ix1, iy1, nx, ny, base, free_top;
};

// Checks the options and the scene's extent; throws std::invalid_argument.
SceneGrid ComputeSceneGrid(const std::vector<Stone>& stones, const OctomapWriteOptions& o) {
  const internal::OptionCheck Require("WriteStonesOctomap");
  Require(!stones.empty(), "there are no stones");
  Require(std::isfinite(o.resolution) && o.resolution >= 0.001 && o.resolution <= 1.0,
          "resolution = " + FormatDouble(o.resolution) + " must be in [0.001, 1]");
  Require(std::isfinite(o.prism_depth) && o.prism_depth > 0,
          "prism_depth = " + FormatDouble(o.prism_depth) + " must be finite and > 0");
  Require(std::isfinite(o.floor_depth) && o.floor_depth >= 0,
          "floor_depth = " + FormatDouble(o.floor_depth) + " must be finite and >= 0");
  Require(std::isfinite(o.noise_stddev) && o.noise_stddev >= 0,
          "noise_stddev = " + FormatDouble(o.noise_stddev) + " must be finite and >= 0");
  Require(std::isfinite(o.border) && o.border >= 0,
          "border = " + FormatDouble(o.border) + " must be finite and >= 0");
  const double res = o.resolution;
  Eigen::Vector2d lo = stones.front().BoundingBox().min, hi = stones.front().BoundingBox().max;
  double z_lo = stones.front().z(), z_hi = stones.front().z();
  for (const Stone& s : stones) {
    lo = lo.cwiseMin(s.BoundingBox().min);
    hi = hi.cwiseMax(s.BoundingBox().max);
    z_lo = std::min(z_lo, s.z());
    z_hi = std::max(z_hi, s.z());
  }
  lo.array() -= o.border;
  hi.array() += o.border;
  const double limit = static_cast<double>(kKeyOffset - 8);
  auto index = [&](double coordinate, const char* what) {
    const double v = std::floor(coordinate / res);
    Require(std::abs(v) < limit, std::string("the scene's ") + what + " = " +
                                     FormatDouble(coordinate) +
                                     " m is outside OctoMap's key range at this resolution");
    return static_cast<std::int64_t>(v);
  };
  SceneGrid g{};
  g.ix0 = index(lo.x(), "x");
  g.iy0 = index(lo.y(), "y");
  g.ix1 = index(hi.x(), "x") + 1;
  g.iy1 = index(hi.y(), "y") + 1;
  g.nx = g.ix1 - g.ix0;
  g.ny = g.iy1 - g.iy0;
  Require(g.nx * g.ny <= 100'000'000, "the scene has " + std::to_string(g.nx * g.ny) +
                                          " voxel columns, more than 10^8");
  const double bottom = o.floor_depth > 0 ? z_lo - o.floor_depth : z_lo - o.prism_depth;
  auto level = [&](double z, const char* what) {
    const double v = std::round(z / res);
    Require(std::abs(v) < limit - 8, std::string("the ") + what + " z = " + FormatDouble(z) +
                                         " m is outside OctoMap's key range at this resolution");
    return static_cast<std::int64_t>(v);
  };
  g.base = level(bottom, "lowest");
  g.free_top = level(z_hi, "highest") + 2;
  return g;
}

}  // namespace

std::uint64_t EstimateOctomapWriteBytes(const std::vector<Stone>& stones,
                                        const OctomapWriteOptions& o) {
  const SceneGrid g = ComputeSceneGrid(stones, o);
  const auto columns = static_cast<std::uint64_t>(g.nx * g.ny);
  // Voxels set per column, at most: the floor, the prism up to the highest stone, the free space
  // above it (at least one voxel).
  const auto levels = static_cast<std::uint64_t>(std::max<std::int64_t>(g.free_top - g.base, 1) +
                                                 (o.floor_depth > 0 ? 1 : 0) + 1);
  return columns * (sizeof(double) + levels * kOctomapBytesPerVoxel);
}

OctomapWriteStats WriteStonesOctomap(const std::vector<Stone>& stones,
                                     const OctomapWriteOptions& o, const std::string& path) {
  const internal::OptionCheck Require("WriteStonesOctomap");
  const std::uint64_t estimate = EstimateOctomapWriteBytes(stones, o);
  Require(estimate <= kMaxOctomapWriteBytes,
          "the scene would need about " + FormatDouble(static_cast<double>(estimate) / (1 << 20)) +
              " MiB of memory at resolution " + FormatDouble(o.resolution) +
              " m, more than the limit of " +
              std::to_string(kMaxOctomapWriteBytes >> 20) +
              " MiB; use a coarser resolution or a smaller scene");
  const SceneGrid g = ComputeSceneGrid(stones, o);
  const auto t0 = Clock::now();
  OctomapWriteStats stats;
  stats.format = EndsWith(path, ".ot") ? OctomapFormat::kFull : OctomapFormat::kBinary;
  const double res = o.resolution;
  const std::int64_t ix0 = g.ix0, iy0 = g.iy0, ix1 = g.ix1, iy1 = g.iy1, nx = g.nx, ny = g.ny;
  const double limit = static_cast<double>(kKeyOffset - 8);
  auto index = [&](double coordinate, const char* what) {
    const double v = std::floor(coordinate / res);
    Require(std::abs(v) < limit, std::string("the scene's ") + what + " = " +
                                     FormatDouble(coordinate) +
                                     " m is outside OctoMap's key range at this resolution");
    return static_cast<std::int64_t>(v);
  };
  auto level = [&](double z, const char* what) {
    const double v = std::round(z / res);
    Require(std::abs(v) < limit - 8, std::string("the ") + what + " z = " + FormatDouble(z) +
                                         " m is outside OctoMap's key range at this resolution");
    return static_cast<std::int64_t>(v);
  };
  const std::int64_t base = g.base;
  const std::int64_t free_top = g.free_top;

  // The surface z of every column: the highest stone whose interior holds the cell centre.
  std::vector<double> surface(static_cast<std::size_t>(nx * ny),
                              std::numeric_limits<double>::quiet_NaN());
  for (const Stone& s : stones) {
    const BoundingBox2d box = s.BoundingBox();
    const std::int64_t ax = std::max<std::int64_t>(index(box.min.x(), "x") - 1, ix0);
    const std::int64_t bx = std::min<std::int64_t>(index(box.max.x(), "x") + 1, ix1 - 1);
    const std::int64_t ay = std::max<std::int64_t>(index(box.min.y(), "y") - 1, iy0);
    const std::int64_t by = std::min<std::int64_t>(index(box.max.y(), "y") + 1, iy1 - 1);
    for (std::int64_t iy = ay; iy <= by; ++iy) {
      for (std::int64_t ix = ax; ix <= bx; ++ix) {
        const Eigen::Vector2d center((ix + 0.5) * res, (iy + 0.5) * res);
        if (!s.Contains(center, 1e-12)) continue;
        double& z = surface[static_cast<std::size_t>((iy - iy0) * nx + (ix - ix0))];
        if (std::isnan(z) || s.z() > z) z = s.z();
      }
    }
  }

  octomap::OcTree tree(res);
  const float occupied_value = tree.getClampingThresMaxLog();
  const float free_value = tree.getClampingThresMinLog();
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(x + kKeyOffset),
                              static_cast<octomap::key_type>(y + kKeyOffset),
                              static_cast<octomap::key_type>(z + kKeyOffset));
  };
  const bool has_floor = o.floor_depth > 0;
  for (std::int64_t iy = iy0; iy < iy1; ++iy) {
    for (std::int64_t ix = ix0; ix < ix1; ++ix) {
      const double z = surface[static_cast<std::size_t>((iy - iy0) * nx + (ix - ix0))];
      std::int64_t first_free = base;  // Gap column without floor: free from the prism base.
      if (has_floor) {
        tree.setNodeValue(key(ix, iy, base - 1), occupied_value, true);
        ++stats.occupied_voxels;
      }
      if (!std::isnan(z)) {
        ++stats.stone_columns;
        const double noisy = o.noise_stddev > 0 ? z + o.noise_stddev * noise(rng) : z;
        const std::int64_t top = std::max(level(noisy, "noisy surface"), base + 1);  // Top face.
        for (std::int64_t v = base; v < top; ++v) {
          tree.setNodeValue(key(ix, iy, v), occupied_value, true);
          ++stats.occupied_voxels;
        }
        first_free = top;
      }
      if (o.free_space) {
        for (std::int64_t v = first_free; v < std::max(free_top, first_free + 1); ++v) {
          tree.setNodeValue(key(ix, iy, v), free_value, true);
          ++stats.free_voxels;
        }
      }
    }
  }
  tree.updateInnerOccupancy();
  stats.build_ms = MillisecondsSince(t0);

  const auto t1 = Clock::now();
  // The header as OctoMap's writeBinaryConst() / AbstractOcTree::write() write it (ours, so that
  // the library's debug output "done." stays off), then the library's tree encoders.
  std::ostringstream out;
  out.precision(17);
  if (stats.format == OctomapFormat::kBinary) {
    tree.toMaxLikelihood();
    tree.prune();
    out << kBinaryMagic;
  } else {
    tree.prune();
    out << kFullMagic;
  }
  out << "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id " << tree.getTreeType() << "\nsize " << tree.size() << "\nres "
      << tree.getResolution() << "\ndata\n";
  if (stats.format == OctomapFormat::kBinary) {
    tree.writeBinaryData(out);
  } else {
    tree.writeData(out);
  }
  if (!out) throw TerrainError(path, "", "OctoMap could not encode the tree");
  stats.num_nodes = tree.size();
  stats.num_leaves = tree.getNumLeafNodes();
  const std::string bytes = out.str();
  stats.bytes = bytes.size();
  internal::WriteFileAtomically(path, bytes);
  stats.write_ms = MillisecondsSince(t1);
  return stats;
}

}  // namespace terrain_io

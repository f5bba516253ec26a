#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "terrain_io/height_map.h"
#include "terrain_io/stone.h"
#include "terrain_io/terrain_error.h"

namespace terrain_io {

// OctoMap files (https://octomap.github.io), read and written with the OctoMap library. No
// OctoMap type appears in this header; the library is a private dependency of terrain_io.
//
//  - ".bt", binary: header "# Octomap OcTree binary file", "id", "size", "res", "data", then
//    the tree as 2 bits per child (max-likelihood occupancy: free, occupied, unknown, inner).
//  - ".ot", full: header "# Octomap OcTree file", ..., then every node's value (and, for
//    ColorOcTree / OcTreeStamped, its colour / time stamp) with an 8-bit child mask.
//
// The format is told by the first line, not by the file name. OctoMap's own readers neither
// check for truncation nor bound the tree depth, so the reader here first checks the whole
// structure (header fields, depth <= 16, every byte present, node count equal to "size", no
// trailing bytes) and only then lets OctoMap build the tree: a damaged file is a TerrainError,
// never a crash or a partially read map.

/// Which of the two OctoMap file formats.
enum class OctomapFormat { kBinary, kFull };

/// Options of ReadOctomapHeightMap() / ParseOctomapHeightMap().
struct OctomapReadOptions {
  /// Occupied voxels whose top face is below min_z are ignored (e.g. a floor far below the
  /// stones). Default -infinity (none ignored).
  double min_z = -std::numeric_limits<double>::infinity();
  /// Occupied voxels whose top face is above max_z are ignored (e.g. a ceiling). Default
  /// +infinity.
  double max_z = std::numeric_limits<double>::infinity();
  /// A file whose header announces more nodes is rejected before anything is allocated.
  /// Default 50'000'000 (about 2 GB of OctoMap nodes).
  std::uint64_t max_nodes = 50'000'000;
  /// A map whose occupied voxels span more (x, y) cells is rejected. Default 25'000'000 (e.g.
  /// 100 m x 100 m at 2 cm, 225 MB of height map).
  std::uint64_t max_cells = 25'000'000;
};

/// What the file held.
struct OctomapInfo {
  OctomapFormat format{OctomapFormat::kBinary};
  /// The header's "id", e.g. "OcTree" or "ColorOcTree".
  std::string tree_type;
  /// Voxel side, m.
  double resolution{0.0};
  /// Nodes of the tree (inner nodes and leaves), as in the header's "size".
  std::uint64_t num_nodes{0};
  std::uint64_t num_leaves{0};
  std::uint64_t num_occupied_leaves{0};
  /// Occupied leaves entirely outside [min_z, max_z].
  std::uint64_t num_occupied_leaves_ignored{0};
};

/// The result of reading an OctoMap into a height map.
struct OctomapHeightMap {
  /// The top surface of the occupied voxels, one cell per voxel column (cell side = the map's
  /// resolution, cells aligned with the voxels), over the (x, y) bounding box of the occupied
  /// voxels. Columns with an occupied voxel are kSurface (height = top face of the highest
  /// occupied voxel in [min_z, max_z]); columns with free voxels only are kFree; the others
  /// kUnknown.
  HeightMap height_map;
  OctomapInfo info;
  /// Reading and checking the bytes and building the OctoMap tree, ms.
  double read_ms{0.0};
  /// Extracting the height map from the tree, ms.
  double height_map_ms{0.0};
};

/// Reads an OctoMap file (.bt or .ot, told by its first line) into a height map.
/// @throws TerrainError (file = path, json_path "") if the file cannot be read, is not an
///   OctoMap file, is truncated or corrupted, has an unsupported tree type (.ot: OcTree,
///   ColorOcTree and OcTreeStamped are supported), is empty (no nodes or no occupied voxel in
///   [min_z, max_z]) or exceeds max_nodes / max_cells. The message says what is wrong and where
///   (byte offset).
/// @throws std::invalid_argument if options are invalid (NaN bounds, min_z > max_z).
[[nodiscard]] OctomapHeightMap ReadOctomapHeightMap(const std::string& path,
                                                    const OctomapReadOptions& options = {});

/// As ReadOctomapHeightMap() on the bytes of a file.
/// @param file_name_for_errors  used as TerrainError::file().
[[nodiscard]] OctomapHeightMap ParseOctomapHeightMap(const std::string& bytes,
                                                     const std::string& file_name_for_errors,
                                                     const OctomapReadOptions& options = {});

/// Options of WriteStonesOctomap(): how stones are turned into voxels. Lengths in m.
struct OctomapWriteOptions {
  /// Voxel side, in [0.001, 1]. Default 0.02.
  double resolution = 0.02;
  /// Without a floor, every stone is a solid prism from (the lowest stone's z - prism_depth) up
  /// to its own z. > 0. Default 0.1.
  double prism_depth = 0.1;
  /// If > 0, a floor: a slab one voxel thick under the whole scene with its top floor_depth
  /// below the lowest stone, and every prism reaches down to it. 0: no floor. Default 0.
  double floor_depth = 0.0;
  /// Standard deviation of Gaussian noise added to the surface height of every column, >= 0.
  /// Default 0.
  double noise_stddev = 0.0;
  /// Seed of the noise. Default 0.
  std::uint64_t seed = 0;
  /// Mark the space above every column of the scene, up to two voxels above the highest stone,
  /// as free (as a sensor looking down would): gaps become kFree cells, not kUnknown.
  /// Default true.
  bool free_space = true;
  /// The scene (floor, free space) covers the stones' bounding box grown by this, >= 0.
  /// Default 0.1.
  double border = 0.1;
};

/// What WriteStonesOctomap() did.
struct OctomapWriteStats {
  OctomapFormat format{OctomapFormat::kBinary};
  /// Voxel columns whose cell centre is on a stone.
  std::uint64_t stone_columns{0};
  /// Voxels set occupied / free (before OctoMap's pruning).
  std::uint64_t occupied_voxels{0};
  std::uint64_t free_voxels{0};
  /// Nodes and leaves of the written (pruned) tree.
  std::uint64_t num_nodes{0};
  std::uint64_t num_leaves{0};
  std::uint64_t bytes{0};
  double build_ms{0.0};
  double write_ms{0.0};
};

/// Memory per voxel set while WriteStonesOctomap() builds the tree (OctoMap's leaf and inner
/// nodes before pruning), measured: about 50 bytes (docs in terrain_io/README.md).
inline constexpr std::uint64_t kOctomapBytesPerVoxel = 50;
/// The most memory WriteStonesOctomap() may need (its estimate): 2 GiB.
inline constexpr std::uint64_t kMaxOctomapWriteBytes = std::uint64_t{2} << 30;

/// An upper estimate of the memory WriteStonesOctomap() needs: voxel columns x (8 bytes + the
/// voxels set per column x kOctomapBytesPerVoxel).
/// @throws std::invalid_argument as WriteStonesOctomap() for bad options or scenes.
[[nodiscard]] std::uint64_t EstimateOctomapWriteBytes(const std::vector<Stone>& stones,
                                                      const OctomapWriteOptions& options);

/// Rasterizes stones into an OctoMap and writes it to path: ".ot" gives the full format, any
/// other name the binary one (.bt). A voxel column is on a stone if its centre is (with the
/// highest stone where stones overlap); its top voxel is the one whose top face is nearest to the
/// stone's z (plus noise), so the surface height is within half a voxel of z without noise.
/// The file is written atomically (a temporary file in the same directory, then renamed).
/// @throws std::invalid_argument if stones is empty, an option is out of range, or the scene
///   does not fit OctoMap's key range (+-32768 voxels) or exceeds 10^8 columns, or its
///   EstimateOctomapWriteBytes() exceeds kMaxOctomapWriteBytes (checked before any work).
/// @throws TerrainError (file = path) if the file cannot be written.
OctomapWriteStats WriteStonesOctomap(const std::vector<Stone>& stones,
                                     const OctomapWriteOptions& options, const std::string& path);

}  // namespace terrain_io

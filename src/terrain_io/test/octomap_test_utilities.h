#pragma once

// Test helpers that build OctoMap files with the OctoMap library directly (tests may see
// OctoMap; terrain_io's public headers do not).

#include <cstdint>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

namespace terrain_io::test {

/// The bytes of a .bt file of the tree, in the format of OctoMap's writeBinary() (max-likelihood,
/// pruned): header + OccupancyOcTreeBase::writeBinaryData().
[[nodiscard]] std::string BinaryFileBytes(octomap::OcTree* tree);

/// The bytes of a .ot file (AbstractOcTree::write(): header + writeData()).
[[nodiscard]] std::string FullFileBytes(const octomap::AbstractOcTree& tree);

/// A small tree: a 10 x 6 voxel slab of occupied voxels with its top face at z = 0.1 (res
/// 0.02) whose corner is at the origin, a column of free voxels above it, and a free 4 x 4
/// patch next to it.
[[nodiscard]] std::string SmallBinaryFile();

/// Writes bytes to path (plain, for test inputs).
void WriteBytes(const std::string& path, const std::string& bytes);

}  // namespace terrain_io::test

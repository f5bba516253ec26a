#include "octomap_test_utilities.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace terrain_io::test {

std::string BinaryFileBytes(octomap::OcTree* tree) {
  tree->toMaxLikelihood();
  tree->prune();
  std::ostringstream out;
  out.precision(17);
  out << "# Octomap OcTree binary file\n# test\n#\nid " << tree->getTreeType() << "\nsize "
      << tree->size() << "\nres " << tree->getResolution() << "\ndata\n";
  tree->writeBinaryData(out);
  return out.str();
}

std::string FullFileBytes(const octomap::AbstractOcTree& tree) {
  std::ostringstream out;
  tree.write(out);
  return out.str();
}

std::string SmallBinaryFile() {
  octomap::OcTree tree(0.02);
  for (int x = 0; x < 10; ++x) {
    for (int y = 0; y < 6; ++y) {
      tree.updateNode(octomap::point3d((x + 0.5f) * 0.02f, (y + 0.5f) * 0.02f, 0.09f), true);
      tree.updateNode(octomap::point3d((x + 0.5f) * 0.02f, (y + 0.5f) * 0.02f, 0.11f), false);
    }
  }
  for (int x = 12; x < 16; ++x) {
    for (int y = 0; y < 4; ++y) {
      tree.updateNode(octomap::point3d((x + 0.5f) * 0.02f, (y + 0.5f) * 0.02f, 0.05f), false);
    }
  }
  return BinaryFileBytes(&tree);
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace terrain_io::test

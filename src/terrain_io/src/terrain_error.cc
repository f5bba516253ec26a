#include "terrain_io/terrain_error.h"

#include <utility>

namespace terrain_io {
namespace {

std::string Compose(const std::string& file, const std::string& json_path,
                    const std::string& problem) {
  if (json_path.empty()) return file + ": " + problem;
  return file + ": " + json_path + ": " + problem;
}

}  // namespace

TerrainError::TerrainError(std::string file, std::string json_path, std::string problem)
    : std::runtime_error(Compose(file, json_path, problem)),
      file_(std::move(file)),
      json_path_(std::move(json_path)),
      problem_(std::move(problem)) {}

}  // namespace terrain_io

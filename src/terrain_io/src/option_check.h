#pragma once

// Internal helper of terrain_io's option validation. Not installed.

#include <stdexcept>
#include <string>

namespace terrain_io::internal {

/// The check of one options struct: `const OptionCheck Require("GridTerrainOptions");` then
/// `Require(ok, what)` throws std::invalid_argument("GridTerrainOptions: " + what) unless ok.
class OptionCheck {
 public:
  explicit OptionCheck(const char* options) : options_(options) {}
  void operator()(bool ok, const std::string& what) const {
    if (!ok) throw std::invalid_argument(std::string(options_) + ": " + what);
  }

 private:
  const char* options_;
};

}  // namespace terrain_io::internal

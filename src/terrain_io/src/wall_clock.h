#pragma once

// Internal helper of terrain_io's stage statistics (wall-clock times). Not installed.

#include <chrono>

namespace terrain_io::internal {

/// Wall-clock milliseconds since t0 (steady clock).
inline double MillisecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace terrain_io::internal

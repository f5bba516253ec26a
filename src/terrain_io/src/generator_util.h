#pragma once

// Internal helpers of the terrain generators (terrain_generator.cc, terrain_family.cc). Not
// installed.

#include <random>
#include <vector>

#include <Eigen/Core>

namespace terrain_io::internal {

/// Uniform in [0, 1) from the top 53 bits: unlike std::uniform_real_distribution, the same on
/// every standard library, so a seed gives the same terrain on every platform.
inline double Uniform01(std::mt19937_64* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

/// The axis-aligned rectangle [x0, x1] x [y0, y1], CCW from (x0, y0).
inline std::vector<Eigen::Vector2d> Rectangle(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

}  // namespace terrain_io::internal

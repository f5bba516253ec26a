#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "terrain_io/stone.h"
#include "terrain_io/terrain.h"

/// Expects the string `haystack` to contain `needle`.
#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_PRED_FORMAT2(::testing::IsSubstring, needle, haystack)

namespace terrain_io::test {

/// True iff the interiors of a and b overlap by more than tol (separating-axis test on the edge
/// normals of both convex polygons).
[[nodiscard]] bool InteriorsOverlap(const Stone& a, const Stone& b, double tol = 1e-9);

/// True iff the two vertex lists describe the same polygon up to a cyclic shift, within tol.
[[nodiscard]] bool SamePolygon(const std::vector<Eigen::Vector2d>& a,
                               const std::vector<Eigen::Vector2d>& b, double tol);

/// A conservative plannability check of the footstep model: the two front feet move one at a
/// time, alternating (either foot first); the swing foot moves by at most `step` in |dx| and |dy|;
/// after every step |x_l - x_r| <= sprawl and |y_l - y_r| <= sprawl; feet stand on sample points
/// of the stones (a lattice of the given spacing plus each stone's vertices pulled 1e-6 inwards,
/// plus the start feet). Succeeds when both feet are in the goal polygon.
/// @returns the number of steps of a shortest plan, or nullopt if none exists on the samples.
[[nodiscard]] std::optional<int> PlanOnSamples(const Terrain& terrain, double step, double sprawl,
                                               double spacing);

}  // namespace terrain_io::test

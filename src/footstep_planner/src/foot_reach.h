#pragma once
// Internal: per-foot step-count lower bounds (the footstep planner's cost-to-go for gcs_core's
// path search, SolveOptions::cost_to_go).
//
// Each foot on its own: a foot at point x of stone i needs at least
//   k_i(x) = min { k : x in R_k(i) }
// steps to reach the goal, where R_0(i) = stone i meets the goal polygon and R_k(i) = R_{k-1}(i)
// united with, for every stone j the foot can step to from i (within `step` in x and y, within
// max_step_up in height; j = i too, for vertex copies), the points of stone i within `step` of
// R_{k-1}(j). Every step moves one foot, so a stance (x_left, x_right) needs at least
// k(x_left) + k(x_right) steps, whatever the sprawl and the order of the feet. R_k(i) is kept as
// a union of at most `max_boxes` axis-aligned boxes containing it (each new box is the exact
// bounding box of stone i clipped to a grown box; the closest two are hulled when there are more),
// so the bound only gets weaker, never invalid. Computed once per plan, levels until a fixpoint.

#include <chrono>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "terrain_io/terrain.h"

namespace footstep_planner::internal {

class FootReach {
 public:
  /// Stops at `deadline` (between levels: the bounds computed so far stay valid; before the
  /// first level: no bound at all, Steps() is 0).
  FootReach(const terrain_io::Terrain& terrain, double step, double max_step_up,
            std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt,
            int max_boxes = 8, int max_level = 1000);

  /// Steps a foot on `stone` somewhere in the box [lo, hi] needs at least to reach the goal;
  /// a large number (1e9) if it cannot at all.
  [[nodiscard]] int Steps(int stone, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;
  [[nodiscard]] int levels() const { return levels_; }
  /// Every level was built (no deadline hit): kUnreachable from Steps() is then a proof.
  [[nodiscard]] bool fixpoint() const { return fixpoint_; }

  static constexpr int kUnreachable = 1000000000;

 private:
  struct Box {
    Eigen::Vector2d lo, hi;
  };
  std::vector<std::vector<std::pair<int, std::vector<Box>>>> history_;  // per stone: (level, union)
  int levels_ = 0;
  bool fixpoint_ = false;
};

}  // namespace footstep_planner::internal

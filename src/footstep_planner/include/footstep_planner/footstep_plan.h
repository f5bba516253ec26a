#pragma once
/// @file
/// @brief A footstep plan for the two front feet, with its statistics.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "footstep_planner/footstep_graph.h"
#include "gcs_core/solve_result.h"

namespace footstep_planner {

/// One stance: both front feet and their stones; `moved` is the foot that stepped into it.
struct Stance {
  Eigen::Vector2d left = Eigen::Vector2d::Zero();
  Eigen::Vector2d right = Eigen::Vector2d::Zero();
  int left_stone = -1;
  int right_stone = -1;
  Moved moved = Moved::kNone;  ///< kNone only for steps[0], the start
};

struct FootstepPlan {
  gcs::SolveStatus status = gcs::SolveStatus::kSolverFailure;
  double cost = 0;
  double lower_bound = 0;
  double gap = 0;
  std::vector<Stance> steps;  ///< steps[0] is the start
  gcs::SolveStats gcs_stats;
  FootstepGraphStats graph_stats;
  double foot_reach_ms = 0;   ///< building the per-foot step bounds (PlannerOptions::foot_reach_bound)
  int foot_reach_levels = 0;  ///< their step counts (levels) up to the fixpoint
  std::string message;
  [[nodiscard]] bool is_success() const {
    return status == gcs::SolveStatus::kOptimal || status == gcs::SolveStatus::kFeasible;
  }
};

const char* ToString(Moved moved);

}  // namespace footstep_planner

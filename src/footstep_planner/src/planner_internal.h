#pragma once
// Internal: the part of PlanFootsteps after the graph is built (the solve and the plan from its
// result), shared with the re-planner.

#include <chrono>
#include <optional>
#include <vector>

#include "footstep_planner/footstep_graph.h"
#include "footstep_planner/footstep_plan.h"
#include "footstep_planner/planner_options.h"
#include "foot_reach.h"
#include "gcs_core/solve_result.h"
#include "gcs_core/warm_start.h"
#include "terrain_io/terrain.h"

namespace footstep_planner::internal {

struct GraphToSolve {
  const FootstepGraph* graph = nullptr;
  /// Per stone index of the graph's PairVertex: the index in the terrain's stones (nullptr: the
  /// same index). The re-planner's graph keeps removed and moved stones under their old indices.
  const std::vector<int>* terrain_stone = nullptr;
  const FootReach* reach = nullptr;  ///< per-foot step bounds on the terrain, or none
  int start_left = -1;               ///< the start feet's stones in the terrain
  int start_right = -1;
};

/// The wall-clock deadline of a plan started at t0: t0 + options.solve.time_limit (none if that
/// is infinite). Every phase of the plan (per-foot bounds, graph, solve) stops at the one deadline.
std::optional<std::chrono::steady_clock::time_point> PlanDeadline(const PlannerOptions& options,
                                                                  std::chrono::steady_clock::time_point t0);

/// BuildFootstepGraph, stopping at `deadline` (if given) instead of options.solve.time_limit
/// from now.
FootstepGraph BuildFootstepGraphUntil(const terrain_io::Terrain& terrain, const PlannerOptions& options,
                                      std::optional<std::chrono::steady_clock::time_point> deadline);

/// Solves the graph (options.solve with the footstep planner's settings: centering, the
/// per-foot cost-to-go, the time left until `deadline`; none left: kTimeLimit without a solve)
/// and fills `plan` from the result (status, cost, bound, stances with the terrain's stone
/// indices, stats; graph_ms counted as building, total time from t0).
/// @returns the solver's result (for a warm start).
gcs::SolveResult SolveGraph(const terrain_io::Terrain& terrain, const GraphToSolve& graph,
                            const PlannerOptions& options, std::optional<gcs::WarmStart> warm,
                            double graph_ms, std::chrono::steady_clock::time_point t0,
                            std::optional<std::chrono::steady_clock::time_point> deadline,
                            FootstepPlan* plan);

}  // namespace footstep_planner::internal

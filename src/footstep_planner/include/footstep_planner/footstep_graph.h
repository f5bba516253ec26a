#pragma once
/// @file
/// @brief The graph of convex sets of the footstep problem: vertices are (left stone, right
/// stone) pairs with their 4-D product set (eq. 2), found by exploration from the start
/// (Algorithm 1); edges move exactly one foot (eq. 4).

#include <vector>

#include "footstep_planner/planner_options.h"
#include "gcs_core/graph_of_convex_sets.h"
#include "terrain_io/terrain.h"

namespace footstep_planner {

/// Which foot an edge moves.
enum class Moved { kNone, kLeft, kRight };

struct PairVertex {
  int left_stone = -1;   ///< index into terrain.stones (-1 for source and target)
  int right_stone = -1;
  int copy = 0;          ///< vertex copy index (max_visits > 1)
};

struct StepEdge {
  Moved moved = Moved::kNone;  ///< kNone: a zero-motion link (copies) or the edge into the target
};

struct FootstepGraphStats {
  int pairs_explored = 0;     ///< stone pairs popped by the exploration
  int candidates = 0;         ///< candidate steps: the moved foot's stones' boxes within the step
  int candidates_lp = 0;      ///< candidates that needed an LP (survived the bounding-box test)
  double build_ms = 0;
  /// The options' solve.time_limit (wall clock) ran out while building: the graph is partial
  /// and must not be solved (PlanFootsteps reports kTimeLimit).
  bool timed_out = false;
  /// PlannerOptions::reachability_precheck proved the goal unreachable: the graph holds only the
  /// source and the target, no edge (PlanFootsteps reports kInfeasible without solving). In a
  /// FootstepPlan also set when PlannerOptions::foot_reach_bound proved it before the graph.
  bool unreachable = false;
  int precheck_pairs = 0;     ///< stone pairs the pre-check reached
  double precheck_ms = 0;     ///< time of the pre-check (part of build_ms)
};

/// x = [x_left, y_left, x_right, y_right] at every vertex.
struct FootstepGraph {
  gcs::GraphOfConvexSets graph;
  gcs::VertexId source = -1;  ///< the start stance (a point)
  gcs::VertexId target = -1;  ///< both feet in the goal polygon
  std::vector<PairVertex> vertices;  ///< per vertex id
  std::vector<StepEdge> edges;       ///< per edge id
  FootstepGraphStats stats;
};

/// Builds the graph. @pre the terrain is valid (terrain_io::ValidateTerrain) and the options
/// checked (CheckPlannerOptions).
FootstepGraph BuildFootstepGraph(const terrain_io::Terrain& terrain, const PlannerOptions& options);

}  // namespace footstep_planner

#pragma once
/// @file
/// @brief Replanner: plans on a terrain, then re-plans after single stones move or disappear,
/// editing the kept graph and warm-starting the solve from the last plan (issue 16 item 4).

#include <memory>

#include "footstep_planner/footstep_plan.h"
#include "footstep_planner/planner_options.h"
#include "terrain_io/terrain.h"

namespace footstep_planner {

/// What the last Replanner::Plan() reused.
struct ReplanStats {
  /// The graph was built from the terrain (the first plan; after an edit of a start stone, of a
  /// stone that now holds a start foot, or after a plan whose graph was partial or never built
  /// because the pre-check proved the goal unreachable) instead of edited.
  bool from_scratch = false;
  int edits = 0;             ///< stone edits applied since the previous plan
  double edit_ms = 0;        ///< editing (or building) the graph, wall clock
  int vertices_removed = 0;  ///< by the edits
  int vertices_added = 0;
  int edges_added = 0;
  /// The solve's warm start (gcs::SolveStats::warm_start_used): 0 none, 1 the last bound only,
  /// 2 also the last path, still feasible, as the first incumbent.
  int warm_start_used = 0;
  /// The warm-started solve did not settle (certify or prove infeasible): the graph was built
  /// from scratch and solved again, and the plan is the better of the two with the better
  /// bound (the search's way over many prefixes of equal bound depends on the graph's edge
  /// order, which edits change).
  bool cold_fallback = false;
};

/// A footstep planner that keeps its graph and its last result between plans.
///
/// The first Plan() is PlanFootsteps (same graph, same solve). MoveStone and RemoveStone edit
/// the kept graph at once: the vertices of the stone's pairs go, and for a moved stone its new
/// pairs and steps come in by exploring from the vertices within a step of it (so the graph is
/// the one PlanFootsteps would build on the edited terrain, up to ids and vertices no longer
/// reachable). The next Plan() solves it warm-started (gcs::SolveOptions::warm_start) from the
/// last plan: its path, if untouched, is the first incumbent, and its bound still covers every
/// path that uses no new step. Plans equal PlanFootsteps' on the edited terrain in cost (both
/// certified), and every bound is valid.
///
/// Not thread-safe. Stone indices are those of terrain(), which the edits keep current.
class Replanner final {
 public:
  /// @throws std::invalid_argument for bad options (CheckPlannerOptions); terrain_io::TerrainError
  /// for an invalid terrain.
  Replanner(terrain_io::Terrain terrain, PlannerOptions options);
  ~Replanner();
  Replanner(const Replanner&) = delete;
  Replanner& operator=(const Replanner&) = delete;

  /// The plan on the current terrain (see the class comment). Its gcs_stats.total_ms and
  /// build_ms include the edits applied since the previous plan.
  FootstepPlan Plan();

  /// Stone `index` of terrain() becomes `stone` (moved, turned, resized, raised).
  /// @throws std::out_of_range for a bad index; terrain_io::TerrainError if the terrain would be
  /// invalid (then nothing changes).
  void MoveStone(int index, terrain_io::Stone stone);
  /// Stone `index` of terrain() disappears (later indices shift down by one, as in a vector).
  /// @throws std::out_of_range for a bad index; terrain_io::TerrainError if the terrain would be
  /// invalid (a start foot off every stone; then nothing changes).
  void RemoveStone(int index);

  [[nodiscard]] const terrain_io::Terrain& terrain() const;
  [[nodiscard]] const ReplanStats& last_stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace footstep_planner

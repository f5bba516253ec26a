#pragma once
// Internal: the footstep graph kept between plans and edited in place when one stone changes
// (the re-planner's graph, footstep_planner/replanner.h).
//
// Its stones are indexed in the order they were added: a removed stone keeps its index (dead),
// a moved stone is removed and added again under a new index. After every edit the graph's live
// part is the graph BuildFootstepGraph would build on the live stones (the same stone pairs and
// steps; other vertex and edge ids), plus vertices that are no longer reachable from the start
// (left in place: no path uses them).

#include <chrono>
#include <memory>
#include <optional>

#include "footstep_planner/footstep_graph.h"
#include "footstep_planner/planner_options.h"
#include "terrain_io/terrain.h"

namespace footstep_planner::internal {

class EditableFootstepGraph {
 public:
  /// Builds the graph (BuildFootstepGraph), within `deadline` if given (else within
  /// options.solve.time_limit from now; edits always get that limit from their start).
  /// @pre as BuildFootstepGraph's.
  EditableFootstepGraph(const terrain_io::Terrain& terrain, const PlannerOptions& options,
                        std::optional<std::chrono::steady_clock::time_point> deadline = std::nullopt);
  ~EditableFootstepGraph();
  EditableFootstepGraph(const EditableFootstepGraph&) = delete;
  EditableFootstepGraph& operator=(const EditableFootstepGraph&) = delete;

  /// The graph; PairVertex stones are indices into terrain().stones.
  [[nodiscard]] const FootstepGraph& graph() const;
  /// Every stone ever added, removed ones included (they are in no vertex).
  [[nodiscard]] const terrain_io::Terrain& terrain() const;
  [[nodiscard]] int start_left_stone() const;
  [[nodiscard]] int start_right_stone() const;
  /// The last build or edit ran out of options.solve.time_limit: the graph is partial.
  [[nodiscard]] bool timed_out() const;

  /// Removes every vertex with `stone` (and its edges). @pre a live stone, not a start stone.
  /// @returns the vertices removed.
  int RemoveStone(int stone);
  /// Adds `stone` with its steps from every vertex and the exploration from the pairs it makes.
  /// @returns its index.
  int AddStone(const terrain_io::Stone& stone);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace footstep_planner::internal

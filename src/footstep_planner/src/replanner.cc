#include "footstep_planner/replanner.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "foot_reach.h"
#include "gcs_core/shortest_path.h"
#include "graph_edit.h"
#include "planner_internal.h"

namespace footstep_planner {

namespace {
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

struct Replanner::Impl {
  terrain_io::Terrain terrain;  // the current terrain (public indices)
  PlannerOptions options;
  std::unique_ptr<internal::EditableFootstepGraph> graph;
  bool rebuild = true;          // the next plan builds the graph from the terrain
  std::vector<int> graph_of;    // per terrain stone: its index in the graph's stones
  std::vector<int> terrain_of;  // per graph stone: its index in the terrain (-1: removed)
  std::optional<gcs::WarmStart> warm;
  ReplanStats stats;            // of the last plan
  ReplanStats pending;          // of the edits since
  double pending_ms = 0;

  void RebuildMaps() {
    terrain_of.assign(graph->terrain().stones.size(), -1);
    for (int i = 0; i < static_cast<int>(graph_of.size()); ++i) terrain_of[graph_of[i]] = i;
  }

  // The edit would touch a start stone or put a start foot on the edited stone: the source's
  // stones change, which the graph edits do not follow; the next plan rebuilds.
  bool TouchesStart(int index, const terrain_io::Stone* moved) const {
    if (!graph) return true;
    const int g = graph_of[index];
    if (g == graph->start_left_stone() || g == graph->start_right_stone()) return true;
    return moved != nullptr && (moved->Contains(terrain.start.left, 1e-9) || moved->Contains(terrain.start.right, 1e-9));
  }
};

Replanner::Replanner(terrain_io::Terrain terrain, PlannerOptions options)
    : impl_(std::make_unique<Impl>()) {
  CheckPlannerOptions(options);
  terrain_io::ValidateTerrain(terrain);
  impl_->terrain = std::move(terrain);
  impl_->options = std::move(options);
}

Replanner::~Replanner() = default;

const terrain_io::Terrain& Replanner::terrain() const { return impl_->terrain; }
const ReplanStats& Replanner::last_stats() const { return impl_->stats; }

void Replanner::MoveStone(int index, terrain_io::Stone stone) {
  Impl& m = *impl_;
  if (index < 0 || index >= static_cast<int>(m.terrain.stones.size()))
    throw std::out_of_range("Replanner::MoveStone: no stone " + std::to_string(index) + " in a terrain of " +
                            std::to_string(m.terrain.stones.size()));
  terrain_io::Terrain next = m.terrain;
  next.stones[index] = stone;
  terrain_io::ValidateTerrain(next);
  const auto t0 = Clock::now();
  ++m.pending.edits;
  if (!m.rebuild && m.TouchesStart(index, &stone)) m.rebuild = true;
  if (!m.rebuild) {
    const int before = m.graph->graph().graph.num_vertices();
    const int edges_before = m.graph->graph().graph.num_edges();
    m.pending.vertices_removed += m.graph->RemoveStone(m.graph_of[index]);
    m.graph_of[index] = m.graph->AddStone(stone);
    m.RebuildMaps();
    m.pending.vertices_added += m.graph->graph().graph.num_vertices() - before;
    m.pending.edges_added += m.graph->graph().graph.num_edges() - edges_before;
    if (m.graph->timed_out()) m.rebuild = true;
  }
  m.terrain = std::move(next);
  m.pending_ms += MsSince(t0);
}

void Replanner::RemoveStone(int index) {
  Impl& m = *impl_;
  if (index < 0 || index >= static_cast<int>(m.terrain.stones.size()))
    throw std::out_of_range("Replanner::RemoveStone: no stone " + std::to_string(index) + " in a terrain of " +
                            std::to_string(m.terrain.stones.size()));
  terrain_io::Terrain next = m.terrain;
  next.stones.erase(next.stones.begin() + index);
  terrain_io::ValidateTerrain(next);
  const auto t0 = Clock::now();
  ++m.pending.edits;
  if (!m.rebuild && m.TouchesStart(index, nullptr)) m.rebuild = true;
  if (!m.rebuild) {
    m.pending.vertices_removed += m.graph->RemoveStone(m.graph_of[index]);
    m.graph_of.erase(m.graph_of.begin() + index);
    m.RebuildMaps();
  }
  m.terrain = std::move(next);
  m.pending_ms += MsSince(t0);
}

FootstepPlan Replanner::Plan() {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  m.stats = m.pending;
  m.pending = ReplanStats{};
  const double edits_before_plan = m.pending_ms;  // the edits' time, spent before t0
  double graph_ms = m.pending_ms;
  m.pending_ms = 0;
  // One deadline for everything this plan does (graph, per-foot bounds, solves).
  const auto deadline = internal::PlanDeadline(m.options, t0);
  if (m.rebuild) {
    const auto tb = Clock::now();
    m.graph = std::make_unique<internal::EditableFootstepGraph>(m.terrain, m.options, deadline);
    m.graph_of.resize(m.terrain.stones.size());
    for (int i = 0; i < static_cast<int>(m.graph_of.size()); ++i) m.graph_of[i] = i;
    m.RebuildMaps();
    m.warm.reset();
    m.stats.from_scratch = true;
    graph_ms += MsSince(tb);
    // A partial graph, or one never explored (the pre-check proved the goal unreachable),
    // cannot be edited: the next plan builds again.
    m.rebuild = m.graph->timed_out() || m.graph->graph().stats.unreachable;
  }
  m.stats.edit_ms = graph_ms;
  const FootstepGraph& fg = m.graph->graph();
  FootstepPlan plan;
  plan.graph_stats = fg.stats;
  plan.graph_stats.build_ms = graph_ms;
  if (fg.stats.timed_out) {
    plan.status = gcs::SolveStatus::kTimeLimit;
    plan.gcs_stats.build_ms = graph_ms;
    plan.gcs_stats.total_ms = MsSince(t0) + edits_before_plan;
    plan.message = "the time limit ran out while building the graph";
    return plan;
  }
  if (fg.stats.unreachable) {
    plan.status = gcs::SolveStatus::kInfeasible;
    plan.gcs_stats.build_ms = graph_ms;
    plan.gcs_stats.total_ms = MsSince(t0) + edits_before_plan;
    plan.message = "infeasible: the goal cannot be reached from the start on the stones, proven before "
                   "building the graph";
    return plan;
  }
  const int a0 = m.terrain.FindStone(m.terrain.start.left), b0 = m.terrain.FindStone(m.terrain.start.right);
  std::optional<internal::FootReach> reach;
  if (m.options.foot_reach_bound && !m.options.solve.cost_to_go) {
    const auto tr = Clock::now();
    reach.emplace(m.terrain, m.options.step, m.options.max_step_up, deadline);
    plan.foot_reach_ms = MsSince(tr);
    plan.foot_reach_levels = reach->levels();
    const int left = reach->Steps(a0, m.terrain.start.left, m.terrain.start.left);
    const int right = reach->Steps(b0, m.terrain.start.right, m.terrain.start.right);
    if (reach->fixpoint() &&
        (left >= internal::FootReach::kUnreachable || right >= internal::FootReach::kUnreachable)) {
      // Proven without the solve; the warm start stays that of the last solve (its revision
      // makes every later change of the graph count as new).
      plan.status = gcs::SolveStatus::kInfeasible;
      plan.graph_stats.unreachable = true;
      plan.gcs_stats.build_ms = graph_ms;
      plan.gcs_stats.total_ms = MsSince(t0) + edits_before_plan;
      plan.message = std::string("infeasible: the ") + (left >= internal::FootReach::kUnreachable ? "left" : "right") +
                     " foot cannot reach the goal from its start by steps within the step and height limits";
      return plan;
    }
  }
  internal::GraphToSolve gs;
  gs.graph = &fg;
  gs.terrain_stone = &m.terrain_of;
  gs.reach = reach ? &*reach : nullptr;
  gs.start_left = a0;
  gs.start_right = b0;
  const gcs::SolveResult r = internal::SolveGraph(m.terrain, gs, m.options, m.warm, graph_ms, t0, deadline, &plan);
  m.stats.warm_start_used = r.stats.warm_start_used;
  m.warm = gcs::MakeWarmStart(fg.graph, fg.source, fg.target, r);
  const bool proven = r.status == gcs::SolveStatus::kOptimal || r.status == gcs::SolveStatus::kInfeasible;
  const bool time_left = !deadline || Clock::now() < *deadline;
  if (!proven && !m.stats.from_scratch && time_left) {
    // Not settled on the edited graph: where the search has to wander over many prefixes of
    // equal bound (terrains that need the reachability boxes), its way depends on the order of
    // the graph's edges, which the edits change. Solve the graph built from scratch too, as
    // PlanFootsteps would, and keep the better plan with the better of the two bounds (both
    // are valid bounds of the same problem).
    m.stats.cold_fallback = true;
    const auto tb = Clock::now();
    m.graph = std::make_unique<internal::EditableFootstepGraph>(m.terrain, m.options, deadline);
    for (int i = 0; i < static_cast<int>(m.graph_of.size()); ++i) m.graph_of[i] = i;
    m.RebuildMaps();
    const double rebuild_ms = MsSince(tb);
    m.rebuild = m.graph->timed_out() || m.graph->graph().stats.unreachable;
    FootstepPlan cold;
    const FootstepGraph& cg = m.graph->graph();
    if (!m.rebuild) {
      internal::GraphToSolve cs = gs;
      cs.graph = &cg;
      const gcs::SolveResult r2 = internal::SolveGraph(m.terrain, cs, m.options, std::nullopt,
                                                       rebuild_ms, tb, deadline, &cold);
      m.warm = gcs::MakeWarmStart(cg.graph, cg.source, cg.target, r2);
      if (cold.is_success() || !plan.is_success()) {
        const bool had = plan.is_success();
        const FootstepPlan warm_plan = plan;
        if (!had || cold.cost < plan.cost - 1e-9) {
          plan.status = cold.status;
          plan.cost = cold.cost;
          plan.steps = cold.steps;
          plan.message = cold.message;
        }
        plan.gcs_stats = cold.gcs_stats;
        plan.graph_stats = cold.graph_stats;
        plan.gcs_stats.build_ms += graph_ms;
        if (plan.is_success()) {
          // Both bounds are valid for the same problem.
          const double bound = std::max(cold.lower_bound, had ? warm_plan.lower_bound : cold.lower_bound);
          plan.lower_bound = std::min(bound, plan.cost);
          plan.gap = std::max(0.0, (plan.cost - plan.lower_bound) / std::max(std::abs(plan.cost), 1e-9));
          plan.status = plan.gap <= m.options.solve.optimality_gap ? gcs::SolveStatus::kOptimal
                                                                  : gcs::SolveStatus::kFeasible;
          m.warm->lower_bound = std::max(m.warm->lower_bound, plan.lower_bound);
        }
      }
    }
  }
  // SolveGraph's total is from t0; the edits before this call count too.
  plan.gcs_stats.total_ms = MsSince(t0) + edits_before_plan;
  return plan;
}

}  // namespace footstep_planner

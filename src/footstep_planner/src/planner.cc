#include "footstep_planner/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include "gcs_core/shortest_path.h"
#include "foot_reach.h"
#include "planner_internal.h"

namespace footstep_planner {

FootstepPlan PlanFootsteps(const terrain_io::Terrain& terrain, const PlannerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto ms_since_start = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  CheckPlannerOptions(options);
  FootstepPlan plan;
  // The per-foot step bounds first (cheap): if a start foot cannot reach the goal at all, no plan
  // exists, and the graph is never built.
  std::optional<internal::FootReach> reach;
  const int a0 = terrain.FindStone(terrain.start.left), b0 = terrain.FindStone(terrain.start.right);
  const auto deadline = internal::PlanDeadline(options, t0);
  if (options.foot_reach_bound && !options.solve.cost_to_go) {
    reach.emplace(terrain, options.step, options.max_step_up, deadline);
    plan.foot_reach_ms = ms_since_start();
    plan.foot_reach_levels = reach->levels();
    const int left = reach->Steps(a0, terrain.start.left, terrain.start.left);
    const int right = reach->Steps(b0, terrain.start.right, terrain.start.right);
    if (reach->fixpoint() &&
        (left >= internal::FootReach::kUnreachable || right >= internal::FootReach::kUnreachable)) {
      plan.status = gcs::SolveStatus::kInfeasible;
      plan.graph_stats.unreachable = true;
      plan.gcs_stats.total_ms = ms_since_start();
      plan.message = std::string("infeasible: the ") + (left >= internal::FootReach::kUnreachable ? "left" : "right") +
                     " foot cannot reach the goal from its start by steps within the step and height "
                     "limits, proven before building the graph";
      return plan;
    }
  }
  const FootstepGraph fg = internal::BuildFootstepGraphUntil(terrain, options, deadline);
  plan.graph_stats = fg.stats;
  if (fg.stats.timed_out) {
    // options.solve.time_limit is wall clock over the whole plan, graph building included.
    plan.status = gcs::SolveStatus::kTimeLimit;
    plan.gcs_stats.build_ms = fg.stats.build_ms;
    plan.gcs_stats.total_ms = ms_since_start();
    plan.message = "the time limit of " + std::to_string(options.solve.time_limit) +
                   " s ran out while building the graph (" + std::to_string(fg.stats.pairs_explored) +
                   " stone pairs explored, " + std::to_string(fg.graph.num_vertices()) + " vertices)";
    return plan;
  }
  if (fg.stats.unreachable) {
    plan.status = gcs::SolveStatus::kInfeasible;
    plan.gcs_stats.build_ms = fg.stats.build_ms;
    plan.gcs_stats.vertices = fg.graph.num_vertices();
    plan.gcs_stats.total_ms = ms_since_start();
    plan.message = "infeasible: the goal cannot be reached from the start on the stones (" +
                   std::to_string(fg.stats.precheck_pairs) +
                   " stone pairs reachable by steps within the step, sprawl and height limits, none "
                   "with both feet on the goal), proven before building the graph";
    return plan;
  }
  internal::GraphToSolve gs;
  gs.graph = &fg;
  gs.reach = reach ? &*reach : nullptr;
  gs.start_left = a0;
  gs.start_right = b0;
  (void)internal::SolveGraph(terrain, gs, options, std::nullopt, fg.stats.build_ms, t0, deadline, &plan);
  return plan;
}

namespace internal {

std::optional<std::chrono::steady_clock::time_point> PlanDeadline(const PlannerOptions& options,
                                                                  std::chrono::steady_clock::time_point t0) {
  if (!std::isfinite(options.solve.time_limit)) return std::nullopt;
  return t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                  std::chrono::duration<double>(options.solve.time_limit));
}

gcs::SolveResult SolveGraph(const terrain_io::Terrain& terrain, const GraphToSolve& gs,
                            const PlannerOptions& options, std::optional<gcs::WarmStart> warm,
                            double graph_ms, std::chrono::steady_clock::time_point t0,
                            std::optional<std::chrono::steady_clock::time_point> deadline,
                            FootstepPlan* plan_out) {
  FootstepPlan& plan = *plan_out;
  const FootstepGraph& fg = *gs.graph;
  const std::vector<int>* map = gs.terrain_stone;
  auto stone = [map](int i) { return map == nullptr || i < 0 ? i : (*map)[i]; };
  gcs::SolveOptions solve = options.solve;
  solve.centering = options.foot_margin;
  solve.warm_start = std::move(warm);
  if (gs.reach != nullptr) {
    // Every step edge costs at least 1 (both cost kinds), the edges into the target 0: the
    // per-foot step counts bound the cost to go.
    const FootReach* reach = gs.reach;
    const int a0 = gs.start_left, b0 = gs.start_right;
    solve.cost_to_go = [&fg, reach, a0, b0, stone](int v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
      if (v == fg.target) return 0.0;
      const PairVertex& pv = fg.vertices[v];
      const int a = v == fg.source ? a0 : stone(pv.left_stone);
      const int b = v == fg.source ? b0 : stone(pv.right_stone);
      return static_cast<double>(reach->Steps(a, lo.head<2>(), hi.head<2>())) +
             static_cast<double>(reach->Steps(b, lo.segment<2>(2), hi.segment<2>(2)));
    };
  }
  gcs::SolveResult r;
  bool out_of_time = false;
  if (deadline) {
    // The time left of the plan's deadline (the per-foot bounds and the graph took the rest).
    solve.time_limit = std::chrono::duration<double>(*deadline - std::chrono::steady_clock::now()).count();
    out_of_time = !(solve.time_limit > 0);
  }
  if (out_of_time) {
    r.status = gcs::SolveStatus::kTimeLimit;
    r.message = "time_limit: the time limit ran out before the solve (graph built in " +
                std::to_string(graph_ms) + " ms)";
    r.stats.vertices = fg.graph.num_vertices();
    r.stats.edges = fg.graph.num_edges();
  } else {
    r = gcs::SolveShortestPath(fg.graph, fg.source, fg.target, solve);
  }
  plan.status = r.status;
  plan.gcs_stats = r.stats;
  plan.gcs_stats.build_ms += graph_ms;  // graph construction counts as building
  plan.gcs_stats.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  plan.message = r.message;
  if (!r.is_success()) return r;
  plan.cost = r.cost;
  plan.lower_bound = r.lower_bound;
  plan.gap = r.gap;
  plan.steps.clear();
  for (size_t i = 0; i < r.path.size(); ++i) {
    const gcs::VertexId v = r.path[i];
    const Eigen::VectorXd& x = r.points[i];
    if (v == fg.target) break;  // the target repeats the last stance
    if (i > 0 && fg.edges[r.path_edges[i - 1]].moved == Moved::kNone) continue;  // zero-motion link
    Stance s;
    s.left = x.head<2>();
    s.right = x.tail<2>();
    s.moved = i == 0 ? Moved::kNone : fg.edges[r.path_edges[i - 1]].moved;
    if (v == fg.source) {
      s.left_stone = terrain.FindStone(s.left);
      s.right_stone = terrain.FindStone(s.right);
    } else {
      s.left_stone = stone(fg.vertices[v].left_stone);
      s.right_stone = stone(fg.vertices[v].right_stone);
    }
    plan.steps.push_back(s);
  }
  return r;
}

}  // namespace internal

}  // namespace footstep_planner

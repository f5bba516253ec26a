// Google Benchmark of the footstep planner on terrains of the paper's sizes.
//   footstep_bench [--benchmark_filter=...]
// Counters: vertices, edges, steps, gap. Time is the full PlanFootsteps (graph build + GCS solve).
#include <benchmark/benchmark.h>

#include "footstep_planner/planner.h"
#include "terrain_io/terrain_generator.h"

namespace fp = footstep_planner;
using terrain_io::GridTerrainOptions;

namespace {

struct Case {
  GridTerrainOptions grid;
  double step, sprawl;
  bool symmetric = false;
  bool exact = false;
};

Case Make(int rows, int cols, double size, double gap, double step, double sprawl, double rot,
          double missing, std::uint64_t seed) {
  Case c;
  c.grid.rows = rows;
  c.grid.cols = cols;
  c.grid.stone_size = size;
  c.grid.gap = gap;
  c.grid.max_rotation_deg = rot;
  c.grid.missing_probability = missing;
  c.grid.seed = seed;
  c.step = step;
  c.sprawl = sprawl;
  return c;
}

void Run(benchmark::State& state, Case c) {
  const auto terrain = c.symmetric ? terrain_io::SymmetricTerrain() : terrain_io::GenerateGridTerrain(c.grid);
  fp::PlannerOptions o;
  o.step = c.step;
  o.sprawl_x = o.sprawl_y = c.sprawl;
  if (c.exact) o.solve.mode = gcs::SolveMode::kExact;
  o.solve.time_limit = 30.0;  // a case that finds no plan in 30 s reports status 0
  fp::FootstepPlan plan;
  for (auto _ : state) {
    plan = fp::PlanFootsteps(terrain, o);
    benchmark::DoNotOptimize(plan.cost);
  }
  state.counters["found"] = plan.is_success() ? 1 : 0;
  state.counters["certified"] = plan.status == gcs::SolveStatus::kOptimal ? 1 : 0;
  state.counters["stones"] = static_cast<double>(terrain.stones.size());
  state.counters["vertices"] = plan.gcs_stats.vertices;
  state.counters["edges"] = plan.gcs_stats.edges;
  state.counters["steps"] = static_cast<double>(plan.steps.size()) - 1;
  state.counters["gap"] = plan.gap;
  state.counters["graph_ms"] = plan.graph_stats.build_ms;
  state.counters["relax_ms"] = plan.gcs_stats.relaxation_ms;
  state.counters["search_ms"] = plan.gcs_stats.search_ms;
  state.counters["search_lps"] = plan.gcs_stats.search_checks;
}

}  // namespace

// 15 stones (paper Fig. 1: 1.88 s).
BENCHMARK_CAPTURE(Run, fig1_15_stones, Make(3, 5, 0.4, 0.15, 0.4, 0.5, 10, 0.0, 1))->Unit(benchmark::kMillisecond);
// Paper Fig. 6 sizes (11.6 s, 23.8 s, 83.2 s).
BENCHMARK_CAPTURE(Run, fig6a_medium, Make(3, 9, 0.35, 0.12, 0.4, 0.5, 10, 0.1, 2))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, fig6b_large, Make(3, 15, 0.35, 0.12, 0.4, 0.5, 10, 0.1, 3))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, fig6c_wide_spans, Make(3, 6, 0.3, 0.1, 0.6, 0.7, 10, 0.0, 4))->Unit(benchmark::kMillisecond);
// Exact mode on the same graphs.
BENCHMARK_CAPTURE(Run, fig1_15_stones_exact, [] { auto c = Make(3, 5, 0.4, 0.15, 0.4, 0.5, 10, 0.0, 1); c.exact = true; return c; }())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, fig6a_medium_exact, [] { auto c = Make(3, 9, 0.35, 0.12, 0.4, 0.5, 10, 0.1, 2); c.exact = true; return c; }())->Unit(benchmark::kMillisecond);
// Symmetric terrain (paper Fig. 10a, unsolved after 7 minutes), certified by the exact mode.
BENCHMARK_CAPTURE(Run, fig10a_symmetric_exact, [] { Case c; c.symmetric = true; c.exact = true; c.step = 0.4; c.sprawl = 0.5; return c; }())->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

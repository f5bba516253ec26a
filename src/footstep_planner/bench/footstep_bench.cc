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
  bool no_search = false;  ///< max_search_checks = 0: relaxation + rounding alone
  bool cbc_only = false;   ///< the plain MICP: exact mode, no search, no warm start, 600 s limit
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
  if (c.no_search) o.solve.max_search_checks = 0;
  o.solve.time_limit = 30.0;  // a case that finds no plan in 30 s reports status 0
  if (c.cbc_only) {
    o.solve.mode = gcs::SolveMode::kExact;
    o.solve.exact_warm_start = false;
    o.solve.max_search_checks = 0;
    o.solve.time_limit = 600.0;
  }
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

// Fields of the paper's graph sizes whose column pitch (0.38-0.40 m) is within the 0.4 m step, as
// in the paper's terrains: a foot can advance one column per step.
// 15 stones (paper Fig. 1: 1.88 s).
BENCHMARK_CAPTURE(Run, paper_15_stones, Make(3, 5, 0.3, 0.08, 0.4, 0.5, 10, 0.0, 1))->Unit(benchmark::kMillisecond);
// Paper Fig. 6 sizes (147 V / 1 073 E: 11.6 s; 251 V / 1 893 E: 23.8 s; 120 V / 1 307 E wide
// spans: 83.2 s).
BENCHMARK_CAPTURE(Run, paper_150v, Make(3, 6, 0.3, 0.08, 0.4, 0.5, 10, 0.1, 2))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, paper_250v, Make(3, 8, 0.3, 0.08, 0.4, 0.5, 10, 0.1, 3))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, paper_wide_spans, Make(2, 8, 0.3, 0.1, 0.5, 0.6, 10, 0.0, 4))->Unit(benchmark::kMillisecond);
// The paper's method alone (no path search) on the first two, for comparison.
BENCHMARK_CAPTURE(Run, paper_15_stones_relaxation_only, [] { auto c = Make(3, 5, 0.3, 0.08, 0.4, 0.5, 10, 0.0, 1); c.no_search = true; return c; }())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, paper_150v_relaxation_only, [] { auto c = Make(3, 6, 0.3, 0.08, 0.4, 0.5, 10, 0.1, 2); c.no_search = true; return c; }())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, paper_250v_relaxation_only, [] { auto c = Make(3, 8, 0.3, 0.08, 0.4, 0.5, 10, 0.1, 3); c.no_search = true; return c; }())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, paper_wide_spans_relaxation_only, [] { auto c = Make(2, 8, 0.3, 0.1, 0.5, 0.6, 10, 0.0, 4); c.no_search = true; return c; }())->Unit(benchmark::kMillisecond);
// The plain MICP (Cbc alone) on the same graphs, for the relaxation + rounding vs exact ratio.
// Minutes per iteration (one iteration each): --benchmark_filter=cbc_only.
BENCHMARK_CAPTURE(Run, paper_15_stones_cbc_only, [] { auto c = Make(3, 5, 0.3, 0.08, 0.4, 0.5, 10, 0.0, 1); c.cbc_only = true; return c; }())->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(Run, paper_150v_cbc_only, [] { auto c = Make(3, 6, 0.3, 0.08, 0.4, 0.5, 10, 0.1, 2); c.cbc_only = true; return c; }())->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(Run, paper_250v_cbc_only, [] { auto c = Make(3, 8, 0.3, 0.08, 0.4, 0.5, 10, 0.1, 3); c.cbc_only = true; return c; }())->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(Run, paper_wide_spans_cbc_only, [] { auto c = Make(2, 8, 0.3, 0.1, 0.5, 0.6, 10, 0.0, 4); c.cbc_only = true; return c; }())->Unit(benchmark::kMillisecond)->Iterations(1);

// Hard fields: column pitch 0.47-0.55 m, more than the 0.4 m step, so feet must shuffle sideways
// to advance: long, intricate optimal plans.
BENCHMARK_CAPTURE(Run, hard_15_stones, Make(3, 5, 0.4, 0.15, 0.4, 0.5, 10, 0.0, 1))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, hard_150v, Make(3, 9, 0.35, 0.12, 0.4, 0.5, 10, 0.1, 2))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, hard_250v, Make(3, 15, 0.35, 0.12, 0.4, 0.5, 10, 0.1, 3))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, hard_wide_spans, Make(3, 6, 0.3, 0.1, 0.6, 0.7, 10, 0.0, 4))->Unit(benchmark::kMillisecond);
// Exact mode.
BENCHMARK_CAPTURE(Run, hard_15_stones_exact, [] { auto c = Make(3, 5, 0.4, 0.15, 0.4, 0.5, 10, 0.0, 1); c.exact = true; return c; }())->Unit(benchmark::kMillisecond);
// Symmetric terrain (paper Fig. 10a, unsolved after 7 minutes).
BENCHMARK_CAPTURE(Run, fig10a_symmetric, [] { Case c; c.symmetric = true; c.step = 0.4; c.sprawl = 0.5; return c; }())->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Run, fig10a_symmetric_relaxation_only, [] { Case c; c.symmetric = true; c.no_search = true; c.step = 0.4; c.sprawl = 0.5; return c; }())->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

// footstep_compare: the planner's three ways of solving, on N random fields.
//   footstep_compare [N=100] [rows=2] [cols=4] [stone=0.3] [gap=0.08] [exact_every=1]
// For each seeded field (seeds 1000, 1001, ...):
//   default  = path search, then relaxation + rounding on the pruned graph if needed;
//   paper    = relaxation + rounding alone (max_search_checks = 0), the paper's method;
//   exact    = the mixed-integer program with Cbc alone (search and warm start off), 60 s limit, on every
//              exact_every-th field (it is slow).
// The reference optimum of a field is any certified result (default or exact). Prints per-field
// lines and a summary: how often the paper's method equals the optimum, its gap distribution, how
// often the default certifies, and median times with the speed ratios.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "footstep_planner/planner.h"
#include "terrain_io/terrain_generator.h"

namespace fp = footstep_planner;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 100;
  const int rows = argc > 2 ? std::atoi(argv[2]) : 2;
  const int cols = argc > 3 ? std::atoi(argv[3]) : 4;
  const double stone = argc > 4 ? std::atof(argv[4]) : 0.3;
  const double gap = argc > 5 ? std::atof(argv[5]) : 0.08;
  const int exact_every = argc > 6 ? std::max(1, std::atoi(argv[6])) : 1;
  int with_opt = 0, paper_equal = 0, default_cert = 0, no_plan = 0, exact_runs = 0;
  std::vector<double> paper_gaps, t_default, t_paper, t_exact, t_paper_exactfields;
  for (int k = 0; k < n; ++k) {
    terrain_io::GridTerrainOptions g;
    g.rows = rows;
    g.cols = cols;
    g.stone_size = stone;
    g.gap = gap;
    g.seed = 1000 + k;
    g.max_rotation_deg = 20;
    g.size_jitter = 0.2;
    g.missing_probability = 0.15;
    const auto terrain = terrain_io::GenerateGridTerrain(g);
    fp::PlannerOptions o;
    o.solve.time_limit = 60.0;
    const auto d = fp::PlanFootsteps(terrain, o);
    o.solve.max_search_checks = 0;
    const auto p = fp::PlanFootsteps(terrain, o);
    fp::FootstepPlan x;
    const bool run_exact = k % exact_every == 0;
    if (run_exact) {
      o.solve.mode = gcs::SolveMode::kExact;
      o.solve.exact_warm_start = false;  // Cbc alone: the plain mixed-integer program
      x = fp::PlanFootsteps(terrain, o);
      ++exact_runs;
      t_exact.push_back(x.gcs_stats.total_ms);
      t_paper_exactfields.push_back(p.gcs_stats.total_ms);
    }
    double opt = NAN;
    if (d.status == gcs::SolveStatus::kOptimal) opt = d.cost;
    else if (run_exact && x.status == gcs::SolveStatus::kOptimal) opt = x.cost;
    default_cert += d.status == gcs::SolveStatus::kOptimal;
    t_default.push_back(d.gcs_stats.total_ms);
    t_paper.push_back(p.gcs_stats.total_ms);
    if (d.status == gcs::SolveStatus::kInfeasible) ++no_plan;
    if (std::isfinite(opt)) {
      ++with_opt;
      const bool same = p.is_success() && std::abs(p.cost - opt) < 1e-6;
      paper_equal += same;
      paper_gaps.push_back(p.is_success() ? (p.cost - opt) / opt : 1.0);
    }
    std::printf("field %3d: %3zu stones %4d V %5d E | default %s %g (bound %g) %.1f ms | paper %s %g (bound %g) %.1f ms",
                k, terrain.stones.size(), d.gcs_stats.vertices, d.gcs_stats.edges, gcs::ToString(d.status),
                d.cost, d.lower_bound, d.gcs_stats.total_ms, gcs::ToString(p.status), p.cost, p.lower_bound,
                p.gcs_stats.total_ms);
    if (run_exact) std::printf(" | exact %s %g %.1f ms", gcs::ToString(x.status), x.cost, x.gcs_stats.total_ms);
    std::printf("\n");
    std::fflush(stdout);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto pct = [](std::vector<double> v, double q) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))];
  };
  std::printf("\n%d fields (%d x %d, stones %.2f m, gaps %.2f m); %d proven to have no plan\n", n, rows, cols,
              stone, gap, no_plan);
  std::printf("default (search + relaxation) certified optimal: %d of %d\n", default_cert, n - no_plan);
  std::printf("fields with a known optimum: %d; the paper's relaxation + rounding equals it on %d (%.1f%%)\n",
              with_opt, paper_equal, with_opt ? 100.0 * paper_equal / with_opt : 0.0);
  std::printf("paper's gap to the optimum: median %.3g%%, 90th percentile %.3g%%, max %.3g%%\n",
              100 * median(paper_gaps), 100 * pct(paper_gaps, 0.9),
              paper_gaps.empty() ? 0.0 : 100 * *std::max_element(paper_gaps.begin(), paper_gaps.end()));
  std::printf("median time: default %.2f ms, paper %.2f ms\n", median(t_default), median(t_paper));
  if (exact_runs > 0)
    std::printf("exact on %d fields: median %.2f ms; paper on the same fields %.2f ms: exact / paper = %.1fx\n",
                exact_runs, median(t_exact), median(t_paper_exactfields),
                median(t_exact) / std::max(median(t_paper_exactfields), 1e-9));
  return 0;
}

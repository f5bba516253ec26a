// footstep_compare: relaxation + rounding against the exact program on N random fields.
//   footstep_compare [N=100] [rows=2] [cols=4]
// Prints per-field results and a summary: how often the rounded plan equals the exact optimum,
// the gap distribution, and the speed ratio.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "footstep_planner/planner.h"
#include "terrain_io/terrain_generator.h"

namespace fp = footstep_planner;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 100;
  int both = 0, equal = 0, infeasible = 0;
  std::vector<double> gaps, certified_gaps, t_relax, t_exact;
  for (int k = 0; k < n; ++k) {
    terrain_io::GridTerrainOptions g;
    g.rows = argc > 2 ? std::atoi(argv[2]) : 2;
    g.cols = argc > 3 ? std::atoi(argv[3]) : 4;
    g.seed = 1000 + k;
    g.max_rotation_deg = 20;
    g.size_jitter = 0.2;
    g.missing_probability = 0.15;
    const auto terrain = terrain_io::GenerateGridTerrain(g);
    fp::PlannerOptions o;
    const auto r = fp::PlanFootsteps(terrain, o);
    o.solve.mode = gcs::SolveMode::kExact;
    o.solve.time_limit = 60.0;
    const auto x = fp::PlanFootsteps(terrain, o);
    if (x.status != gcs::SolveStatus::kOptimal) {  // no plan, or not proven within 60 s
      ++infeasible;
      continue;
    }
    ++both;
    const bool same = r.is_success() && std::abs(r.cost - x.cost) < 1e-6;
    equal += same;
    const double gap_to_opt = r.is_success() ? (r.cost - x.cost) / x.cost : 1.0;
    gaps.push_back(gap_to_opt);
    certified_gaps.push_back(r.gap);
    t_relax.push_back(r.gcs_stats.total_ms);
    t_exact.push_back(x.gcs_stats.total_ms);
    std::printf("field %3d: %3zu stones %4d V %5d E  relax cost %g (bound %g) %.2f ms | exact %g %.2f ms\n", k,
                terrain.stones.size(), r.gcs_stats.vertices, r.gcs_stats.edges, r.cost, r.lower_bound,
                r.gcs_stats.total_ms, x.cost, x.gcs_stats.total_ms);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  int zero_cert = static_cast<int>(std::count_if(certified_gaps.begin(), certified_gaps.end(), [](double g) { return g <= 1e-9; }));
  std::printf("\nfields with a proven optimum (exact, 60 s limit): %d of %d (%d without)\n", both, n, infeasible);
  std::printf("relaxation+rounding equals the exact optimum: %d of %d (%.1f%%)\n", equal, both, both ? 100.0 * equal / both : 0.0);
  std::printf("gap of rounded cost to the exact optimum: max %.3g%%, median %.3g%%\n",
              gaps.empty() ? 0.0 : 100 * *std::max_element(gaps.begin(), gaps.end()), 100 * median(gaps));
  std::printf("certified gap (cost - bound)/cost = 0 on %d of %d; max %.3g%%\n", zero_cert, both,
              certified_gaps.empty() ? 0.0 : 100 * *std::max_element(certified_gaps.begin(), certified_gaps.end()));
  std::printf("median time: relax %.2f ms, exact %.2f ms, ratio %.1fx\n", median(t_relax), median(t_exact),
              median(t_exact) / std::max(median(t_relax), 1e-9));
  return 0;
}

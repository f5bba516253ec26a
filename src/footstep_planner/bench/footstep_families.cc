// footstep_families: the planner (default options) on the benchmark terrain families, with the
// plain MICP (Cbc alone) side by side on a subset.
//
//   footstep_families [--seeds N=50] [--first-seed S=1000] [--families field,narrow,...]
//                     [--scaled 30,60,120,240,480] [--scaled-seeds N=5] [--cbc-every K=0]
//                     [--cbc-limit 60] [--time-limit 60] [--per-field] [--no-reach]
//                     [--reach-boxes B] [--moat] [--baseline] [--courses L,S,U]
//                     [--course-lr-margin 0.1]
//
// Families: terrain_io/terrain_family.h (field, narrow, wide, symmetric, heights), seeds
// S .. S+N-1; the developers tuned on seeds 0..19 only, so S >= 1000 are held out. "scaled" are
// fields of the field family with about the given number of stones (ScaledFieldOptions), seeds
// S .. S + scaled-seeds - 1. --cbc-every K solves every K-th terrain also with Cbc on the
// mixed-integer program alone (search and warm start off, --cbc-limit seconds): the speed-up
// column is Cbc's time over the planner's, on the terrains where Cbc proved its optimum, and
// Cbc's optimum checks the planner's certified cost. A second line per family gives every Cbc
// run, those stopped by --cbc-limit at the time they stopped: Cbc's wall and CPU median / p95,
// and the CPU speed-up over all of them (">=": a lower bound where Cbc was stopped). Per family: terrains, plans, certified
// (gap 0), infeasible proofs (of them by the stone reachability pre-check), max gap, median / p95
// total wall time and process CPU time of PlanFootsteps (graph building included), median
// vertices / edges, and the process's peak memory at the end. --moat adds, for every family and
// scaled size, the same terrains with every stone whose bounding box meets a band of 0.5 m (more
// than the 0.4 m step) across the middle of the grid removed: terrains without a plan ("moat ..."
// rows), for the time to prove it. --baseline: the planner without its stone pre-check and
// per-foot step bounds (PlannerOptions::reachability_precheck, foot_reach_bound off), as it was
// before them, for before/after on the same terrains. --courses adds the turning courses of
// terrain_io (GenerateCourseTerrain, narrow stones; seeds as the families'), planned with the
// left-right margin --course-lr-margin following the course (PlannerOptions::course), each plan
// checked by ValidatePlan; "fixed +x" rows are the same terrains with the fixed heading +x,
// counting the plans that break the margin in the course's local frame ("crossed").
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "footstep_planner/plan_validator.h"
#include "footstep_planner/planner.h"
#include "terrain_io/terrain_family.h"

namespace fp = footstep_planner;
using footstep_planner::bench::CpuMs;
using footstep_planner::bench::Quantile;

namespace {

struct Row {
  std::string name;
  int terrains = 0, plans = 0, certified = 0, infeasible = 0, prechecked = 0, timeouts = 0,
      cbc_runs = 0, cbc_optimal = 0, cbc_disagree = 0;
  double max_gap = 0;
  std::vector<double> ms, cpu_ms, vertices, edges, speedup, cbc_ms, speedup_cpu;
  // Every Cbc run, proved or stopped by --cbc-limit (then its time is where it stopped, and its
  // ratio to the planner's a lower bound of the true one).
  std::vector<double> cbc_all_ms, cbc_all_cpu, speedup_all_cpu;
};

/// Plans one terrain and counts it in row: CPU and total time (gcs_stats.total_ms is the whole
/// PlanFootsteps, graph building included), graph size, and the outcome.
fp::FootstepPlan PlanAndCount(const terrain_io::Terrain& terrain, const fp::PlannerOptions& o, Row& row) {
  const double cpu0 = CpuMs();
  fp::FootstepPlan p = fp::PlanFootsteps(terrain, o);
  row.cpu_ms.push_back(CpuMs() - cpu0);
  ++row.terrains;
  row.ms.push_back(p.gcs_stats.total_ms);
  row.vertices.push_back(p.gcs_stats.vertices);
  row.edges.push_back(p.gcs_stats.edges);
  if (p.is_success()) {
    ++row.plans;
    if (p.status == gcs::SolveStatus::kOptimal) ++row.certified;
    row.max_gap = std::max(row.max_gap, p.gap);
  } else if (p.status == gcs::SolveStatus::kInfeasible) {
    ++row.infeasible;
    if (p.graph_stats.unreachable) ++row.prechecked;
  } else if (p.status == gcs::SolveStatus::kTimeLimit) {
    ++row.timeouts;
  }
  return p;
}

// The terrain without the stones whose bounding box meets the band |x - x_mid| <= 0.25 m, x_mid
// the middle of the stones' x range (start and goal platforms kept): no step of at most 0.4 m
// crosses it.
terrain_io::Terrain WithMoat(const terrain_io::Terrain& t) {
  double lo = 1e300, hi = -1e300;
  for (const auto& s : t.stones) {
    const auto b = s.BoundingBox();
    lo = std::min(lo, b.min.x());
    hi = std::max(hi, b.max.x());
  }
  const double mid = 0.5 * (lo + hi);
  terrain_io::Terrain m = t;
  m.stones.clear();
  for (const auto& s : t.stones) {
    const auto b = s.BoundingBox();
    const bool keep = s.name() == "start" || s.name() == "goal" || b.max.x() < mid - 0.25 ||
                      b.min.x() > mid + 0.25;
    if (keep) m.stones.push_back(s);
  }
  return m;
}

void Print(const Row& r) {
  std::printf("%-14s %4d %5d %9d %4d/%-4d %5d %7.3f %9.1f %9.1f %8.1f %8.1f %7.0f %7.0f",
              r.name.c_str(), r.terrains, r.plans, r.certified, r.infeasible, r.prechecked,
              r.timeouts, r.max_gap, Quantile(r.ms, 0.5), Quantile(r.ms, 0.95),
              Quantile(r.cpu_ms, 0.5), Quantile(r.cpu_ms, 0.95), Quantile(r.vertices, 0.5),
              Quantile(r.edges, 0.5));
  if (r.cbc_runs > 0) {
    std::printf("   cbc %d/%d optimal, median %.0f ms, speed-up median %.0fx (min %.0fx), CPU time "
                "%.0fx (min %.0fx)%s",
                r.cbc_optimal, r.cbc_runs, Quantile(r.cbc_ms, 0.5), Quantile(r.speedup, 0.5),
                r.speedup.empty() ? NAN : *std::min_element(r.speedup.begin(), r.speedup.end()),
                Quantile(r.speedup_cpu, 0.5),
                r.speedup_cpu.empty() ? NAN : *std::min_element(r.speedup_cpu.begin(), r.speedup_cpu.end()),
                r.cbc_disagree ? "  COST MISMATCH" : "");
    std::printf("\n%-14s cbc all %d runs (stopped ones at their limit): wall median %.0f / p95 %.0f ms, "
                "CPU median %.0f / p95 %.0f ms; CPU speed-up median %s%.0fx (min %.0fx)",
                "", r.cbc_runs, Quantile(r.cbc_all_ms, 0.5), Quantile(r.cbc_all_ms, 0.95),
                Quantile(r.cbc_all_cpu, 0.5), Quantile(r.cbc_all_cpu, 0.95),
                r.cbc_optimal < r.cbc_runs ? ">= " : "", Quantile(r.speedup_all_cpu, 0.5),
                r.speedup_all_cpu.empty() ? NAN : *std::min_element(r.speedup_all_cpu.begin(), r.speedup_all_cpu.end()));
  }
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 50, scaled_seeds = 5, cbc_every = 0;
  std::uint64_t first = 1000;
  double cbc_limit = 60, time_limit = 60;
  bool per_field = false;
  bool reach = true, moat = false, baseline = false;
  int reach_boxes = gcs::SolveOptions{}.reach_max_boxes;
  std::vector<std::string> families{"field", "narrow", "wide", "symmetric", "heights"};
  std::vector<int> scaled{30, 60, 120, 240, 480};
  std::vector<std::string> courses;
  double course_lr_margin = 0.1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "footstep_families: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seeds") seeds = std::atoi(next().c_str());
    else if (a == "--first-seed") first = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--families") families = spot_io::SplitList(next());
    else if (a == "--scaled") {
      scaled.clear();
      for (const auto& s : spot_io::SplitList(next())) scaled.push_back(std::atoi(s.c_str()));
    } else if (a == "--scaled-seeds") scaled_seeds = std::atoi(next().c_str());
    else if (a == "--cbc-every") cbc_every = std::atoi(next().c_str());
    else if (a == "--cbc-limit") cbc_limit = std::atof(next().c_str());
    else if (a == "--time-limit") time_limit = std::atof(next().c_str());
    else if (a == "--per-field") per_field = true;
    else if (a == "--no-reach") reach = false;
    else if (a == "--moat") moat = true;
    else if (a == "--baseline") baseline = true;
    else if (a == "--reach-boxes") reach_boxes = std::atoi(next().c_str());
    else if (a == "--courses") courses = spot_io::SplitList(next());
    else if (a == "--course-lr-margin") course_lr_margin = std::atof(next().c_str());
    else {
      std::fprintf(stderr, "footstep_families: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("%-14s %4s %5s %9s %9s %5s %7s %9s %9s %8s %8s %7s %7s\n", "family", "n", "plans",
              "certified", "inf/pre", "tlim", "max gap", "med ms", "p95 ms", "med cpu", "p95 cpu",
              "med V", "med E");
  auto run = [&](const std::string& name, const std::vector<terrain_io::TerrainFamilyOptions>& cases,
                 bool with_moat) {
    Row row;
    row.name = name;
    int k = 0;
    for (const auto& c : cases) {
      const terrain_io::Terrain generated = terrain_io::GenerateFamilyTerrain(c);
      const terrain_io::Terrain terrain = with_moat ? WithMoat(generated) : generated;
      fp::PlannerOptions o;
      o.solve.time_limit = time_limit;
      o.solve.reach_heuristic = reach;
      o.solve.reach_max_boxes = reach_boxes;
      if (baseline) {  // the planner before the pre-check and the per-foot bounds
        o.reachability_precheck = false;
        o.foot_reach_bound = false;
      }
      const fp::FootstepPlan p = PlanAndCount(terrain, o, row);
      std::string cbc;
      if (!with_moat && cbc_every > 0 && k % cbc_every == 0) {
        fp::PlannerOptions x = o;
        x.solve.mode = gcs::SolveMode::kExact;
        x.solve.exact_warm_start = false;
        x.solve.max_search_checks = 0;
        x.solve.time_limit = cbc_limit;
        x.reachability_precheck = false;  // the plain MICP: none of the planner's own proofs
        x.foot_reach_bound = false;
        const double qcpu0 = CpuMs();
        const fp::FootstepPlan q = fp::PlanFootsteps(terrain, x);
        const double q_cpu = CpuMs() - qcpu0;
        ++row.cbc_runs;
        const double q_ms = q.gcs_stats.total_ms;
        row.cbc_all_ms.push_back(q_ms);
        row.cbc_all_cpu.push_back(q_cpu);
        row.speedup_all_cpu.push_back(q_cpu / std::max(1e-3, row.cpu_ms.back()));
        const bool proved = q.status == gcs::SolveStatus::kOptimal ||
                            q.status == gcs::SolveStatus::kInfeasible;
        if (proved) {
          ++row.cbc_optimal;
          row.cbc_ms.push_back(q_ms);
          row.speedup.push_back(q_ms / std::max(1e-3, row.ms.back()));
          row.speedup_cpu.push_back(q_cpu / std::max(1e-3, row.cpu_ms.back()));
          // Cbc's proof must match: infeasible both, or a plan whose cost, if certified, is Cbc's.
          bool agree = p.status == gcs::SolveStatus::kInfeasible;
          if (q.status != gcs::SolveStatus::kInfeasible) {
            agree = p.is_success() &&
                    (p.status != gcs::SolveStatus::kOptimal || std::abs(p.cost - q.cost) < 1e-6);
          }
          if (!agree) ++row.cbc_disagree;
        }
        char buf[160];
        std::snprintf(buf, sizeof(buf), "  cbc %s cost %s in %.0f ms (CPU %.0f ms; planner CPU %.1f ms)",
                      gcs::ToString(q.status), q.is_success() ? std::to_string(q.cost).c_str() : "-", q_ms,
                      q_cpu, row.cpu_ms.back());
        cbc = buf;
      }
      if (per_field) {
        std::printf("  %s seed %llu (%dx%d): %zu stones, %s cost %.6g bound %.6g gap %.3f, %.1f ms "
                    "(reach %.1f ms, search %d checks), V %d E %d%s\n",
                    name.c_str(), static_cast<unsigned long long>(c.seed), c.rows, c.cols,
                    terrain.stones.size(), gcs::ToString(p.status), p.cost, p.lower_bound, p.gap,
                    row.ms.back(), p.gcs_stats.reach_ms, p.gcs_stats.search_checks,
                    p.gcs_stats.vertices, p.gcs_stats.edges, cbc.c_str());
        std::fflush(stdout);
      }
      ++k;
    }
    Print(row);
  };
  for (const std::string& f : families) {
    const auto fam = terrain_io::ParseFamilyName(f);
    if (!fam) {
      std::fprintf(stderr, "footstep_families: unknown family %s\n", f.c_str());
      return 2;
    }
    std::vector<terrain_io::TerrainFamilyOptions> cases;
    for (int s = 0; s < seeds; ++s) cases.push_back({*fam, first + s, 0, 0});
    run(f, cases, false);
    if (moat) run("moat " + f, cases, true);
  }
  for (int n : scaled) {
    std::vector<terrain_io::TerrainFamilyOptions> cases;
    for (int s = 0; s < scaled_seeds; ++s) cases.push_back(terrain_io::ScaledFieldOptions(n, first + s));
    run("scaled " + std::to_string(n), cases, false);
    if (moat) run("moat " + std::to_string(n), cases, true);
  }
  for (const std::string& name : courses) {
    const auto shape = terrain_io::ParseCourseName(name);
    if (!shape) {
      std::fprintf(stderr, "footstep_families: unknown course %s (L, S or U)\n", name.c_str());
      return 2;
    }
    for (const bool follow : {true, false}) {
      Row row;
      row.name = "course " + name + (follow ? "" : " +x");
      int invalid = 0, crossed = 0;
      for (int k = 0; k < seeds; ++k) {
        const auto c = terrain_io::GenerateCourseTerrain({*shape, first + k});
        fp::PlannerOptions o;
        o.solve.time_limit = time_limit;
        o.lr_margin = course_lr_margin;
        if (follow) o.course = c.centerline;
        const fp::FootstepPlan p = PlanAndCount(c, o, row);
        if (p.is_success()) {
          if (!fp::ValidatePlan(c, p, o).empty()) ++invalid;
          // The margin in the course's local frame, whichever heading planned it.
          fp::PlannerOptions local = o;
          local.course = c.centerline;
          if (!fp::ValidatePlan(c, p, local).empty()) ++crossed;
        }
        if (per_field) {
          std::printf("  %s seed %llu: %zu stones, %s cost %.6g bound %.6g, %.1f ms\n", row.name.c_str(),
                      static_cast<unsigned long long>(first + k), c.stones.size(),
                      gcs::ToString(p.status), p.cost, p.lower_bound, row.ms.back());
        }
      }
      Print(row);
      std::printf("%-14s %d plans invalid (ValidatePlan with their own options), %d break the margin in the "
                  "course's local frame\n", "", invalid, crossed);
    }
  }
  struct rusage ru {};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak memory %.0f MB\n", ru.ru_maxrss / 1024.0);
  return 0;
}

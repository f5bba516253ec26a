// footstep_replan: re-plans after one-stone edits (Replanner: the kept graph edited, the solve
// warm-started from the last plan) against plans from scratch on the same edited terrains.
//
//   footstep_replan [--seeds N=20] [--first-seed S=1000] [--families field,narrow,...]
//                   [--edits K=10] [--kind mixed|move|remove] [--max-move 0.1] [--max-turn 0.2]
//                   [--scaled 0 (or a stone count: fields of about that many stones)]
//                   [--per-edit]
//
// Per terrain (family, seed S .. S+N-1, terrain_io/terrain_family.h) one plan, then K edits in a
// row, each followed by a re-plan: a grid stone (not the start or goal platform) chosen
// uniformly, moved by a uniform offset in [-max-move, max-move] m along x and y and turned by a
// uniform angle in [-max-turn, max-turn] rad about its centroid, or removed (kind mixed: a third
// of the edits remove). The edit stream has its own seed (the terrain's), so runs repeat. Each
// re-plan is timed (wall: the plan's gcs_stats.total_ms, edits included; CPU: the process's CPU
// time over the edit and the re-plan) and compared with PlanFootsteps on the edited terrain
// (same status; cost equal within 1e-6 when both are certified; re-plan bound <= that cost).
// The load average is printed beside the times: the machine may be shared.
#include <stdlib.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "bench_stats.h"
#include "footstep_planner/planner.h"
#include "footstep_planner/replanner.h"
#include "terrain_io/terrain_family.h"

namespace fp = footstep_planner;
using footstep_planner::bench::CpuMs;
using footstep_planner::bench::Quantile;

namespace {

double Load() {
  double l[1] = {NAN};
  return getloadavg(l, 1) == 1 ? l[0] : NAN;
}

terrain_io::Stone Moved(const terrain_io::Stone& s, double dx, double dy, double angle) {
  const Eigen::Vector2d c = s.Centroid();
  const Eigen::Rotation2Dd r(angle);
  std::vector<Eigen::Vector2d> poly;
  for (const auto& v : s.vertices()) poly.push_back(c + r * (v - c) + Eigen::Vector2d(dx, dy));
  return terrain_io::Stone(s.name(), poly, s.z());
}

struct Row {
  int replans = 0, equal = 0, mismatch = 0, bound_above = 0, infeasible = 0, rebuilt = 0,
      path_kept = 0, on_path = 0;
  std::vector<double> wall, cpu, cpu_on_path, cpu_off_path, scratch_wall, scratch_cpu, first_cpu;
  double load_min = 1e9, load_max = 0;
};

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20, edits = 10, scaled = 0;
  std::uint64_t first = 1000;
  double max_move = 0.1, max_turn = 0.2;
  std::string kind = "mixed";
  bool per_edit = false;
  std::vector<std::string> families{"field", "narrow", "wide", "symmetric", "heights"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "footstep_replan: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--seeds") seeds = std::atoi(next().c_str());
    else if (a == "--first-seed") first = std::strtoull(next().c_str(), nullptr, 10);
    else if (a == "--families") families = spot_io::SplitList(next());
    else if (a == "--edits") edits = std::atoi(next().c_str());
    else if (a == "--kind") kind = next();
    else if (a == "--max-move") max_move = std::atof(next().c_str());
    else if (a == "--max-turn") max_turn = std::atof(next().c_str());
    else if (a == "--scaled") scaled = std::atoi(next().c_str());
    else if (a == "--per-edit") per_edit = true;
    else {
      std::fprintf(stderr, "footstep_replan: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  if (kind != "mixed" && kind != "move" && kind != "remove") {
    std::fprintf(stderr, "footstep_replan: --kind must be mixed, move or remove\n");
    return 2;
  }
  if (scaled > 0) families = {"scaled " + std::to_string(scaled)};
  std::printf("%-12s %6s %6s %8s %6s %6s %7s %9s %9s %9s %9s %9s %9s %9s %9s %10s\n", "family", "replans",
              "equal", "mismatch", "infeas", "rebuilt", "kept", "on path", "wall med", "wall p95",
              "cpu med", "cpu p95", "cpu on", "cpu off", "scratch", "load");
  for (const std::string& f : families) {
    Row row;
    for (int s = 0; s < seeds; ++s) {
      terrain_io::TerrainFamilyOptions to;
      if (scaled > 0) {
        to = terrain_io::ScaledFieldOptions(scaled, first + s);
      } else {
        const auto fam = terrain_io::ParseFamilyName(f);
        if (!fam) {
          std::fprintf(stderr, "footstep_replan: unknown family %s\n", f.c_str());
          return 2;
        }
        to = {*fam, first + static_cast<std::uint64_t>(s), 0, 0};
      }
      const terrain_io::Terrain t0 = terrain_io::GenerateFamilyTerrain(to);
      fp::PlannerOptions o;
      o.solve.time_limit = 60;
      fp::Replanner rp(t0, o);
      const double c0 = CpuMs();
      fp::FootstepPlan last = rp.Plan();
      row.first_cpu.push_back(CpuMs() - c0);
      std::mt19937_64 rng(first + s);
      for (int k = 0; k < edits; ++k) {
        const terrain_io::Terrain& t = rp.terrain();
        std::vector<int> grid;
        for (int i = 0; i < static_cast<int>(t.stones.size()); ++i)
          if (t.stones[i].name() != "start" && t.stones[i].name() != "goal") grid.push_back(i);
        if (grid.empty()) break;
        const int index = grid[std::uniform_int_distribution<size_t>(0, grid.size() - 1)(rng)];
        bool on_path = false;
        if (last.is_success())
          for (const auto& st : last.steps) on_path = on_path || st.left_stone == index || st.right_stone == index;
        const bool remove = kind == "remove" || (kind == "mixed" && rng() % 3 == 0);
        std::uniform_real_distribution<double> d(-max_move, max_move), a(-max_turn, max_turn);
        const double dx = d(rng), dy = d(rng), turn = a(rng);
        const std::string name = t.stones[index].name();
        const double load = Load();
        const double cpu0 = CpuMs();
        if (remove) rp.RemoveStone(index);
        else rp.MoveStone(index, Moved(t.stones[index], dx, dy, turn));
        const fp::FootstepPlan p = rp.Plan();
        const double cpu = CpuMs() - cpu0;
        const double cpu1 = CpuMs();
        const fp::FootstepPlan q = fp::PlanFootsteps(rp.terrain(), o);
        const double scratch_cpu = CpuMs() - cpu1;
        ++row.replans;
        row.load_min = std::min(row.load_min, load);
        row.load_max = std::max(row.load_max, load);
        if (rp.last_stats().from_scratch) ++row.rebuilt;
        if (rp.last_stats().warm_start_used == 2) ++row.path_kept;
        if (on_path) ++row.on_path;
        row.wall.push_back(p.gcs_stats.total_ms);
        row.cpu.push_back(cpu);
        (on_path ? row.cpu_on_path : row.cpu_off_path).push_back(cpu);
        row.scratch_wall.push_back(q.gcs_stats.total_ms);
        row.scratch_cpu.push_back(scratch_cpu);
        bool equal = p.status == q.status;
        if (equal && q.is_success()) equal = std::abs(p.cost - q.cost) <= 1e-6;
        if (p.is_success() && q.status == gcs::SolveStatus::kOptimal && p.lower_bound > q.cost + 1e-6)
          ++row.bound_above;
        if (q.status == gcs::SolveStatus::kInfeasible) ++row.infeasible;
        if (equal) ++row.equal;
        else ++row.mismatch;
        if (per_edit)
          std::printf("  %s seed %llu edit %d: %s %s%s: re-plan %s cost %g bound %g, %.2f ms CPU "
                      "(%.2f wall, graph %d removed / %d added vertices, warm %d); scratch %s cost %g, "
                      "%.2f ms CPU%s\n",
                      f.c_str(), static_cast<unsigned long long>(first + s), k,
                      remove ? "remove" : "move", name.c_str(), on_path ? " (on the path)" : "",
                      gcs::ToString(p.status), p.cost, p.lower_bound, cpu, p.gcs_stats.total_ms,
                      rp.last_stats().vertices_removed, rp.last_stats().vertices_added,
                      rp.last_stats().warm_start_used, gcs::ToString(q.status), q.cost, scratch_cpu,
                      equal ? "" : "  MISMATCH");
        last = p;
      }
    }
    std::printf("%-12s %6d %6d %8d %6d %6d %7d %9d %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f %9.2f %4.1f-%-5.1f\n",
                f.c_str(), row.replans, row.equal, row.mismatch, row.infeasible, row.rebuilt,
                row.path_kept, row.on_path, Quantile(row.wall, 0.5), Quantile(row.wall, 0.95),
                Quantile(row.cpu, 0.5), Quantile(row.cpu, 0.95), Quantile(row.cpu_on_path, 0.5),
                Quantile(row.cpu_off_path, 0.5), Quantile(row.scratch_cpu, 0.5), row.load_min,
                row.load_max);
    if (row.bound_above > 0) std::printf("  %d re-plan bounds above the certified optimum\n", row.bound_above);
    std::fflush(stdout);
  }
  return 0;
}

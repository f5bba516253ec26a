#pragma once
/// @file
/// The random stepping-stone fields of the success benchmarks (spot_sim_fields and
/// spot_pipeline_fields), generated in one place so that both benches walk the same fields:
/// terrain_io::GenerateGridTerrain, column 0 replaced by a start platform, and the stones shrunk
/// by `plan_shrink` for the planner and the gait (GCS optima lie on stone edges; the simulation
/// runs on the full-size stones). Also the small helpers both benches share.
///
/// Both benches are built by spot_pipeline (they plan with footstep_planner, which spot_sim does
/// not depend on); the plan's conversion to a pair plan is spot_pipeline::ToPairPlan.

#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <type_traits>
#include <vector>

#include <spot_kinematics/gait.h>
#include <terrain_io/terrain.h>
#include <terrain_io/terrain_generator.h>

namespace spot_sim {

/// The benchmark grid: 2 rows x 6 columns of 0.3 m stones, 0.08 m gaps, rotations up to 10 deg,
/// size jitter 0.1 (every other field is terrain_io's default; the seed is set per field).
[[nodiscard]] terrain_io::GridTerrainOptions DefaultBenchmarkGrid();

struct BenchmarkFieldOptions {
  terrain_io::GridTerrainOptions grid = DefaultBenchmarkGrid();
  /// m: the planner and the gait see the stones shrunk by this (terrain_io::ShrinkTerrain);
  /// <= 0: the full stones.
  double plan_shrink = 0.05;
  /// m: column 0 becomes one start stone reaching this much further back (WithStartPlatform);
  /// <= 0: the raw grid.
  double start_platform = 0.75;
};

struct BenchmarkField {
  terrain_io::Terrain terrain;       ///< simulated (full-size stones)
  terrain_io::Terrain plan_terrain;  ///< planned on (shrunk by plan_shrink)
};

/// The field of `seed` (grid.seed is overwritten). Throws what terrain_io throws.
[[nodiscard]] BenchmarkField MakeBenchmarkField(const BenchmarkFieldOptions& options,
                                                std::uint64_t seed);

/// Column 0 of a grid (the stones with centroid x <= 0.05) replaced by one rectangle spanning
/// their extent in y and reaching `length` further back: Spot is 1.1 m long, and a grid's first
/// column (one 0.3 m stone per row) has room for the front feet only. The front feet start on it
/// at (x_max - 0.1, +-0.165), the nominal stance width.
[[nodiscard]] terrain_io::Terrain WithStartPlatform(const terrain_io::Terrain& terrain,
                                                    double length);

/// Seeds from "1..30", "1,4,7..9", ...; false (seeds unchanged or partly filled) on bad text or
/// an empty list.
[[nodiscard]] bool ParseSeedList(const std::string& text, std::vector<std::uint64_t>* seeds);

/// The benches run each field in a forked child (a crash or a leak in one field cannot stop the
/// others, and every line is reproducible by itself). The child sends a trivially copyable
/// report, which has an `int n_errors`, then that many doubles (landing errors) through a pipe.
/// read()/write() until n bytes are through; false on an error or end of file.
[[nodiscard]] bool ReadAll(int fd, void* buf, std::size_t n);
bool WriteAll(int fd, const void* buf, std::size_t n);

/// Child side: sends `report` (its n_errors set from errors) and `errors` to fd, then _exit(0).
template <class Report>
[[noreturn]] void SendFieldReportAndExit(int fd, Report report, const std::vector<double>& errors) {
  static_assert(std::is_trivially_copyable_v<Report>);
  std::fflush(stdout);
  report.n_errors = static_cast<int>(errors.size());
  WriteAll(fd, &report, sizeof report);
  if (!errors.empty()) WriteAll(fd, errors.data(), errors.size() * sizeof(double));
  ::close(fd);
  ::_exit(0);
}

/// Parent side: reads the child's report and errors from fd, closes it and waits for the child
/// (its status in *wait_status). False if the child sent no whole report (it crashed).
template <class Report>
[[nodiscard]] bool ReceiveFieldReport(int fd, pid_t child, Report* report,
                                      std::vector<double>* errors, int* wait_status) {
  static_assert(std::is_trivially_copyable_v<Report>);
  errors->clear();
  const bool ok = ReadAll(fd, report, sizeof *report);
  if (ok && report->n_errors > 0) {
    errors->resize(static_cast<std::size_t>(report->n_errors));
    if (!ReadAll(fd, errors->data(), errors->size() * sizeof(double))) errors->clear();
  }
  ::close(fd);
  *wait_status = 0;
  ::waitpid(child, wait_status, 0);
  return ok;
}

}  // namespace spot_sim

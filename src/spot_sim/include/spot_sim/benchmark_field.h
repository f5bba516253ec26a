#pragma once
/// @file
/// The random stepping-stone fields of the success benchmarks (spot_sim_fields and
/// spot_pipeline_fields), generated in one place so that both benches walk the same fields:
/// terrain_io::GenerateGridTerrain, column 0 replaced by a start platform, and the stones shrunk
/// by `plan_shrink` for the planner and the gait (GCS optima lie on stone edges; the simulation
/// runs on the full-size stones). Also the small helpers both benches share.
///
/// The footstep plan's conversion to spot_kinematics' pair plan needs footstep_planner, which
/// the spot_sim library does not link: it is the header-only spot_sim/benchmark_plan.h.

#include <cstdint>
#include <string>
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

/// terrain_io's stones as spot_kinematics' terrain (name, vertices, z).
[[nodiscard]] spot_kinematics::Terrain ToKinematicsTerrain(const terrain_io::Terrain& terrain);

/// Seeds from "1..30", "1,4,7..9", ...; false (seeds unchanged or partly filled) on bad text or
/// an empty list.
[[nodiscard]] bool ParseSeedList(const std::string& text, std::vector<std::uint64_t>* seeds);

/// Median (mean of the two middle values for an even count; 0 for none).
[[nodiscard]] double Median(std::vector<double> values);

/// CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), s.
[[nodiscard]] double ThreadCpuSeconds();

}  // namespace spot_sim

// spot_sim benchmarks: simulated seconds per CPU second (the real-time factor on one core).
//   spot_sim_bench [--benchmark_filter=...]
// Counters: rtf = simulated time / CPU time of the benchmark thread; us_per_step.
#include <benchmark/benchmark.h>
#include <spot_kinematics/gait.h>

#include <spot_control/gait_trajectory.h>
#include "spot_sim/runner.h"
#include "spot_sim/simulator.h"
#include "test_util.h"  // model(), FlatKinematicsTerrain(), shared with the tests

namespace {

using namespace spot_sim;

const spot_kinematics::Model& model() {
  static const spot_kinematics::Model m = spot_kinematics::LoadDefaultModel();
  return m;
}


void run(benchmark::State& state, PdMode mode, int iterations, int steps, bool feedforward) {
  spot_kinematics::Terrain kt;
  kt.stones.push_back({"ground", {{-1.5, -1.0}, {3.0, -1.0}, {3.0, 1.0}, {-1.5, 1.0}}, 0.0});
  const auto gait = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(steps, 0.15), kt);
  if (!gait.is_success()) {
    state.SkipWithError("gait failed");
    return;
  }
  GaitTrajectoryOptions go;
  if (steps == 0) go.final_hold = 5.0;
  const JointTrajectory traj = TrajectoryFromGait(model(), gait.stances, go);
  SimOptions so;
  so.servo.mode = mode;
  spot_control::TrackerOptions to;
  to.feedforward = feedforward;
  so.world.solver_iterations = iterations;
  Simulator sim({terrain_io::Stone("ground", {{-1.5, -1.0}, {3.0, -1.0}, {3.0, 1.0}, {-1.5, 1.0}})}, so);
  double sim_time = 0.0;
  long n_steps = 0;
  bool ok = true;
  for (auto _ : state) {
    const RunResult r = RunTrajectory(sim, traj, {}, to);
    sim_time += r.sim_time;
    n_steps += r.steps;
    ok = ok && r.is_success();
  }
  state.counters["rtf"] = benchmark::Counter(sim_time, benchmark::Counter::kIsRate);
  state.counters["us_per_step"] =
      benchmark::Counter(static_cast<double>(n_steps) * 1e-6, benchmark::Counter::kIsRate |
                                                                 benchmark::Counter::kInvert);
  state.counters["success"] = ok ? 1 : 0;
}

void BM_Stand5s(benchmark::State& s) {
  run(s, s.range(0) ? PdMode::kExplicit : PdMode::kImplicit, static_cast<int>(s.range(1)), 0, false);
}
BENCHMARK(BM_Stand5s)->ArgNames({"explicit", "iters"})
    ->Args({0, 50})->Args({0, 20})->Args({0, 15})->Args({0, 10})->Args({1, 50})
    ->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_Walk4Steps(benchmark::State& s) {
  run(s, PdMode::kImplicit, static_cast<int>(s.range(0)), 4, true);
}
BENCHMARK(BM_Walk4Steps)->ArgNames({"iters"})->Arg(50)->Arg(15)->Arg(10)
    ->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();

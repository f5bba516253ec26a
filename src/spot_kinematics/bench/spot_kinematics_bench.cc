// Targets (issue 3): IK <= 1 us per leg, FK + CoM + Jacobians <= 5 us, 30-step gait <= 1 ms.
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "spot_kinematics/data.h"
#include "spot_kinematics/gait.h"
#include "spot_kinematics/straight_plan.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/kinematics.h"

namespace {
using namespace spot_kinematics;

const Model& model() {
  static const Model m = LoadDefaultModel();
  return m;
}

void BM_LegIk(benchmark::State& state) {
  const Model& m = model();
  std::mt19937_64 rng(1);
  std::vector<Eigen::Vector3d> targets;
  for (int i = 0; i < 1024; ++i) {
    Eigen::Vector3d q;
    for (int k = 0; k < 3; ++k) {
      q(k) = std::uniform_real_distribution<double>(m.q_lower(k) * 0.5 + m.q_upper(k) * 0.5 - 0.2,
                                                     m.q_lower(k) * 0.5 + m.q_upper(k) * 0.5 + 0.2)(rng);
    }
    targets.push_back(LegForwardKinematics(m, Leg::kFrontLeft, q));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(LegInverseKinematics(m, Leg::kFrontLeft, targets[i++ & 1023]));
  }
}
BENCHMARK(BM_LegIk);

void BM_LegWorkspaceMargin(benchmark::State& state) {
  const Model& m = model();
  std::mt19937_64 rng(2);
  std::vector<Eigen::Vector3d> targets;
  for (int i = 0; i < 1024; ++i) {
    Eigen::Vector3d q;
    for (int k = 0; k < 3; ++k) {
      q(k) = std::uniform_real_distribution<double>(m.q_lower(k), m.q_upper(k))(rng);
    }
    targets.push_back(LegForwardKinematics(m, Leg::kFrontLeft, q));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(LegWorkspaceMargin(m, Leg::kFrontLeft, targets[i++ & 1023]));
  }
}
BENCHMARK(BM_LegWorkspaceMargin);

void BM_FkComJacobians(benchmark::State& state) {
  const Model& m = model();
  Data d(m);
  Vector12d q;
  for (int l = 0; l < 4; ++l) q.segment<3>(3 * l) << 0.05, 0.9, -1.6;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 0.45;
  for (auto _ : state) {
    ComputeKinematics(m, d, base, q);
    benchmark::DoNotOptimize(d.com_jacobian.data());
  }
}
BENCHMARK(BM_FkComJacobians);

void BM_CentroidalMap(benchmark::State& state) {
  const Model& m = model();
  Data d(m);
  Vector12d q = Vector12d::Constant(-0.5);
  ForwardKinematics(m, d, Eigen::Isometry3d::Identity(), q);
  for (auto _ : state) {
    ComputeCentroidalMap(m, d);
    benchmark::DoNotOptimize(d.centroidal_map.data());
  }
}
BENCHMARK(BM_CentroidalMap);

void RunGait(benchmark::State& state, const PairPlan& plan, const Terrain& terrain) {
  const Model& m = model();
  std::size_t stances = 0;
  for (auto _ : state) {
    const GaitResult g = BuildGait(m, plan, terrain);
    if (!g.is_success()) state.SkipWithError(g.message.c_str());
    stances = g.stances.size();
    benchmark::DoNotOptimize(g.stances.data());
  }
  state.counters["stances"] = static_cast<double>(stances);
}

/// The target: a 30-step gait (0.15 m steps, the old benchmark's plan).
void BM_Gait30Steps(benchmark::State& state) { RunGait(state, StraightPairPlan(30, 0.15), Terrain{}); }
BENCHMARK(BM_Gait30Steps)->Unit(benchmark::kMicrosecond);

/// 30 steps of the pipeline's longest step (0.4 m).
void BM_Gait30Steps04(benchmark::State& state) { RunGait(state, StraightPairPlan(30, 0.4), Terrain{}); }
BENCHMARK(BM_Gait30Steps04)->Unit(benchmark::kMicrosecond);

/// footstep_plan's output on the built-in default terrain with the pipeline's options (16 steps).
void BM_GaitDefaultTerrain(benchmark::State& state) {
  const std::string data = SPOT_KINEMATICS_TEST_DATA;
  const Terrain terrain = LoadTerrain(data + "/default_terrain.json");
  RunGait(state, LoadPlan(data + "/default_plan_recommended.json", &terrain), terrain);
}
BENCHMARK(BM_GaitDefaultTerrain)->Unit(benchmark::kMicrosecond);

/// footstep_plan's output on a jittered 2 x 8 grid with the pipeline's options (14 steps).
void BM_GaitGridTerrain(benchmark::State& state) {
  const std::string data = SPOT_KINEMATICS_TEST_DATA;
  const Terrain terrain = LoadTerrain(data + "/grid_terrain.json");
  RunGait(state, LoadPlan(data + "/grid_plan_recommended.json", &terrain), terrain);
}
BENCHMARK(BM_GaitGridTerrain)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

// Targets (issue 3): IK <= 1 us per leg, FK + CoM + Jacobians <= 5 us, 30-step gait <= 1 ms.
#include <random>

#include <benchmark/benchmark.h>

#include "spot_kinematics/data.h"
#include "spot_kinematics/gait.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/kinematics.h"

namespace {
using namespace spot_kinematics;

const Model& model() {
  static const Model m = loadDefaultModel();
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
    targets.push_back(legForwardKinematics(m, Leg::kFrontLeft, q));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(legInverseKinematics(m, Leg::kFrontLeft, targets[i++ & 1023]));
  }
}
BENCHMARK(BM_LegIk);

void BM_FkComJacobians(benchmark::State& state) {
  const Model& m = model();
  Data d(m);
  Vector12d q;
  for (int l = 0; l < 4; ++l) q.segment<3>(3 * l) << 0.05, 0.9, -1.6;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 0.45;
  for (auto _ : state) {
    computeKinematics(m, d, base, q);
    benchmark::DoNotOptimize(d.com_jacobian.data());
  }
}
BENCHMARK(BM_FkComJacobians);

void BM_CentroidalMap(benchmark::State& state) {
  const Model& m = model();
  Data d(m);
  Vector12d q = Vector12d::Constant(-0.5);
  forwardKinematics(m, d, Eigen::Isometry3d::Identity(), q);
  for (auto _ : state) {
    computeCentroidalMap(m, d);
    benchmark::DoNotOptimize(d.centroidal_map.data());
  }
}
BENCHMARK(BM_CentroidalMap);

void BM_Gait30Steps(benchmark::State& state) {
  const Model& m = model();
  PairPlan plan;
  plan.status = "optimal";
  PlanStep s;
  s.left = Eigen::Vector3d(0.3, 0.17, 0);
  s.right = Eigen::Vector3d(0.3, -0.17, 0);
  plan.steps.push_back(s);
  for (int i = 0; i < 30; ++i) {
    if (i % 2 == 0) {
      s.left.x() += 0.15;
      s.moved = Side::kLeft;
    } else {
      s.right.x() += 0.15;
      s.moved = Side::kRight;
    }
    plan.steps.push_back(s);
  }
  const Terrain terrain;  // no stones: flat ground at z = 0
  for (auto _ : state) {
    const GaitResult g = buildGait(m, plan, terrain);
    if (!g.is_success()) state.SkipWithError(g.message.c_str());
    benchmark::DoNotOptimize(g.stances.data());
  }
}
BENCHMARK(BM_Gait30Steps)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

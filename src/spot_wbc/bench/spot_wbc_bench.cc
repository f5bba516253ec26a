// spot_wbc_bench: per-footstep solve time over random flat terrains.
//   spot_wbc_bench [--terrains 20] [--pairs 3] [--seed 1] [--lbfgs] [--no-warm-start]
//                  [--hessian exact|partial] [--max-iter 300]
// Each terrain: one flat stone at a random height z in [0, 0.3] m, a random heading, and a
// front-foot plan of `pairs` left/right steps with random lengths in [0.15, 0.25] m and random
// lateral offsets in [-0.03, 0.03] m; spot_kinematics::BuildGait makes the crawl gait (hind
// steps included). Prints median / p95 / max per-step time (build + solve; CPU time of the
// solving thread, and wall time), iterations,
// convergence rate and the peak resident memory of the process.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "spot_kinematics/gait.h"
#include "spot_io/stats.h"
#include "spot_wbc/gait_input.h"
#include "spot_wbc/trajectory.h"

namespace {

spot_kinematics::GaitResult RandomGait(const spot_kinematics::Model& model, std::mt19937_64& rng,
                                       int pairs) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double z = 0.3 * u(rng), yaw = (u(rng) - 0.5) * 2.0 * 3.14159;
  const Eigen::Rotation2Dd R(yaw);
  spot_kinematics::Terrain terrain;
  spot_kinematics::Stone st;
  st.name = "ground";
  for (auto c : {Eigen::Vector2d(-2, -2), Eigen::Vector2d(4, -2), Eigen::Vector2d(4, 2), Eigen::Vector2d(-2, 2)}) {
    st.polygon.push_back(R * c);
  }
  st.z = z;
  terrain.stones.push_back(st);
  spot_kinematics::PairPlan plan;
  plan.status = "optimal";
  Eigen::Vector2d left(0.4, 0.15), right(0.4, -0.15);
  auto push = [&](std::optional<spot_kinematics::Side> moved) {
    spot_kinematics::PlanStep s;
    const Eigen::Vector2d l = R * left, r = R * right;
    s.left = {l.x(), l.y(), z};
    s.right = {r.x(), r.y(), z};
    s.left_stone = s.right_stone = "ground";
    s.moved = moved;
    plan.steps.push_back(s);
  };
  push(std::nullopt);
  for (int i = 0; i < 2 * pairs; ++i) {
    Eigen::Vector2d& foot = i % 2 == 0 ? left : right;
    const double side = i % 2 == 0 ? 0.15 : -0.15;
    foot.x() += 0.15 + 0.1 * u(rng);
    foot.y() = side + 0.06 * (u(rng) - 0.5);
    push(i % 2 == 0 ? spot_kinematics::Side::kLeft : spot_kinematics::Side::kRight);
  }
  return spot_kinematics::BuildGait(model, plan, terrain);
}

}  // namespace

int main(int argc, char** argv) {
  int terrains = 20, pairs = 3, max_iter = 300;
  unsigned seed = 1;
  spot_wbc::WbcOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--terrains") terrains = std::stoi(next());
    else if (a == "--pairs") pairs = std::stoi(next());
    else if (a == "--seed") seed = static_cast<unsigned>(std::stoul(next()));
    else if (a == "--max-iter") max_iter = std::stoi(next());
    else if (a == "--lbfgs") o.ipopt.exact_hessian = false;
    else if (a == "--no-warm-start") o.warm_start = false;
    else if (a == "--hessian") {
      const std::string m = next();
      if (m == "exact") o.hessian = spot_wbc::HessianModel::kExact;
      else if (m == "partial") o.hessian = spot_wbc::HessianModel::kPartial;
      else {
        std::fprintf(stderr, "--hessian: expected exact or partial\n");
        return 2;
      }
    }
    else {
      std::fprintf(stderr, "usage: spot_wbc_bench [--terrains N] [--pairs N] [--seed S] [--lbfgs] [--no-warm-start] [--hessian exact|partial] [--max-iter N]\n");
      return 2;
    }
  }
  o.ipopt.max_iter = max_iter;
  const auto model = spot_kinematics::LoadDefaultModel();
  std::mt19937_64 rng(seed);
  std::vector<double> ms, cpu, iters;
  double sum_solve = 0, sum_hess = 0, sum_jac = 0, sum_fun = 0;
  int steps = 0, converged = 0, gaits_skipped = 0;
  for (int t = 0; t < terrains; ++t) {
    const auto gait = RandomGait(model, rng, pairs);
    if (!gait.is_success()) {
      ++gaits_skipped;
      continue;
    }
    const auto specs = spot_wbc::StepsFromStances(gait.stances);
    const auto plan = spot_wbc::PlanGaitTrajectory(model, specs, o);
    for (const auto& r : plan.steps) {
      ++steps;
      converged += r.is_success() ? 1 : 0;
      ms.push_back(r.total_ms);
      cpu.push_back(r.cpu_ms);
      sum_solve += r.solve_cpu_ms;
      sum_hess += r.hessian_cpu_ms;
      sum_jac += r.jacobian_cpu_ms;
      sum_fun += r.function_cpu_ms;
      iters.push_back(r.iterations);
    }
    std::printf("terrain %d: %zu steps, %d failed\n", t, plan.steps.size(), plan.failures());
    std::fflush(stdout);
  }
  if (ms.empty()) {
    std::printf("no steps\n");
    return 1;
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("hessian %s, warm start %s, %d terrains (%d gaits skipped: BuildGait failed), %d steps\n",
              o.ipopt.exact_hessian ? spot_wbc::ToString(o.hessian) : "limited-memory", o.warm_start ? "on" : "off",
              terrains, gaits_skipped, steps);
  std::printf("per step CPU ms: median %.1f  p95 %.1f  max %.1f  mean %.1f\n", spot_io::Quantile(cpu, 0.5),
              spot_io::Quantile(cpu, 0.95), spot_io::Quantile(cpu, 1.0),
              std::accumulate(cpu.begin(), cpu.end(), 0.0) / static_cast<double>(cpu.size()));
  std::printf("per step wall ms: median %.1f  p95 %.1f  max %.1f  mean %.1f (shared machine: noisy)\n",
              spot_io::Quantile(ms, 0.5), spot_io::Quantile(ms, 0.95), spot_io::Quantile(ms, 1.0),
              std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size()));
  {
    const double k = static_cast<double>(cpu.size());
    const double total = std::accumulate(cpu.begin(), cpu.end(), 0.0) / k;
    std::printf("mean CPU ms per step: build+guess+checks %.1f, Ipopt %.1f = Hessian %.1f + Jacobian %.1f"
                " + functions %.1f + Ipopt/MUMPS %.1f\n",
                total - sum_solve / k, sum_solve / k, sum_hess / k, sum_jac / k, sum_fun / k,
                (sum_solve - sum_hess - sum_jac - sum_fun) / k);
  }
  std::printf("iterations: median %.0f  p95 %.0f\n", spot_io::Quantile(iters, 0.5), spot_io::Quantile(iters, 0.95));
  std::printf("converged: %d / %d = %.1f %%\n", converged, steps, 100.0 * converged / steps);
  std::printf("peak RSS: %.1f MB\n", static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}

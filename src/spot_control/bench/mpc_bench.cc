// spot_control_mpc_bench: the centroidal MPC's solve time along a crawl reference.
//
// The reference is a straight crawl on flat ground (spot_kinematics::StraightPairPlan, the gait
// tracker's reference). Every 1/rate s of reference time the MPC is solved from the reference's
// state disturbed by a seeded random walk (CoM +-2 cm, attitude +-0.03 rad, velocities), warm
// started from the previous solve as in the tracker; the first forces are applied to the MPC's own
// continuous model for the period. Reported: per-solve wall and thread-CPU time (median, p90,
// p99, max), QP iterations, and the rate the p99 allows. Run it niced on a shared machine.
//
//   spot_control_mpc_bench [--steps 8] [--rate 50] [--horizon 16] [--dt 0.04] [--repeat 1]
//                          [--eps-abs E --eps-rel E]   (the QP's tolerances; default: the MPC's)
//                          [--warm-start 1|0] [--polish 1|0]   (negative eps: the default)
// Exit 0 every solve succeeded, 1 a solve failed or the gait could not be built, 2 bad option.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <spot_io/cpu_time.h>
#include <spot_io/option_range.h>
#include <spot_io/stats.h>
#include <spot_kinematics/gait.h>
#include <spot_kinematics/kinematics.h>
#include <spot_kinematics/straight_plan.h>

#include "spot_control/centroidal_mpc.h"
#include "spot_control/gait_trajectory.h"

using spot_io::Quantile;


int main(int argc, char** argv) {
  double steps = 8, horizon = 16, repeat = 1;
  double rate = 50.0, dt = 0.04, eps_abs = -1, eps_rel = -1, warm = 1, polish = 1;
  const std::vector<std::pair<std::string, double*>> names = {
      {"--steps", &steps},     {"--rate", &rate},       {"--horizon", &horizon},
      {"--dt", &dt},           {"--repeat", &repeat},   {"--eps-abs", &eps_abs},
      {"--eps-rel", &eps_rel}, {"--warm-start", &warm}, {"--polish", &polish}};
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    double* target = nullptr;
    for (const auto& [name, ptr] : names) {
      if (a == name) target = ptr;
    }
    if (target == nullptr || i + 1 >= argc) {
      std::fprintf(stderr, "spot_control_mpc_bench: unknown option or missing value: %s\n", a.c_str());
      return 2;
    }
    char* end = nullptr;
    *target = std::strtod(argv[i + 1], &end);
    if (end == argv[i + 1] || *end != '\0') {
      std::fprintf(stderr, "spot_control_mpc_bench: %s needs a number, got '%s'\n", a.c_str(), argv[i + 1]);
      return 2;
    }
  }
  const std::string problem = spot_io::CheckOptionRanges({
      {"--steps", steps, 1, 100}, {"--rate", rate, 1, 1000, "Hz"}, {"--horizon", horizon, 1, 200},
      {"--dt", dt, 0, 1, "s", true}, {"--repeat", repeat, 1, 100}, {"--eps-abs", eps_abs, -1, 1},
      {"--eps-rel", eps_rel, -1, 1}, {"--warm-start", warm, 0, 1}, {"--polish", polish, 0, 1}});
  if (!problem.empty()) {
    std::fprintf(stderr, "spot_control_mpc_bench: %s\n", problem.c_str());
    return 2;
  }
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
  spot_kinematics::Terrain terrain;
  spot_kinematics::Stone ground;
  ground.name = "ground";
  ground.polygon = {{-1.5, -1.0}, {0.6 + 0.25 * steps + 1.5, -1.0}, {0.6 + 0.25 * steps + 1.5, 1.0}, {-1.5, 1.0}};
  terrain.stones.push_back(ground);
  const auto gait = spot_kinematics::BuildGait(model, spot_kinematics::StraightPairPlan(static_cast<int>(steps), 0.25), terrain);
  if (!gait.is_success()) {
    std::fprintf(stderr, "gait: %s\n", gait.message.c_str());
    return 1;
  }
  const spot_control::JointTrajectory ref = spot_control::TrajectoryFromGait(model, gait.stances);
  spot_control::CentroidalMpcOptions o;
  o.horizon = static_cast<int>(horizon);
  o.dt = dt;
  if (eps_abs >= 0) o.qp.eps_abs = eps_abs;
  if (eps_rel >= 0) o.qp.eps_rel = eps_rel;
  o.warm_start = warm != 0;
  o.qp.polish = polish != 0;
  spot_kinematics::Data data(model);
  std::vector<double> wall, cpu, build;
  std::vector<double> iters, factors, setup;
  int polished = 0;
  int inaccurate = 0, failed = 0;
  std::mt19937 rng(1);
  std::normal_distribution<double> n01;
  for (int rep = 0; rep < repeat; ++rep) {
    spot_control::CentroidalMpc mpc(model.total_mass, o);
    Eigen::Matrix<double, 12, 1> offset = Eigen::Matrix<double, 12, 1>::Zero();
    for (double t = ref.start_time(); t < ref.end_time(); t += 1.0 / rate) {
      const spot_control::CentroidalHorizon hz =
          spot_control::CentroidalHorizonFromTrajectory(model, data, ref, t, o);
      // A bounded random walk around the reference state.
      for (int i = 0; i < 12; ++i) {
        const double scale = i < 3 ? 0.03 : i < 6 ? 0.02 : i < 9 ? 0.1 : 0.05;
        offset[i] = std::clamp(0.95 * offset[i] + 0.2 * scale * n01(rng), -scale, scale);
      }
      spot_control::CentroidalState x0 = hz.knots.front().state;
      x0.rpy += offset.segment<3>(0);
      x0.com += offset.segment<3>(3);
      x0.angular_velocity += offset.segment<3>(6);
      x0.com_velocity += offset.segment<3>(9);
      const double c0 = spot_io::ThreadCpuSeconds();
      const spot_control::CentroidalMpcResult r = mpc.Solve(x0, hz);
      const double c1 = spot_io::ThreadCpuSeconds();
      cpu.push_back(c1 - c0);
      wall.push_back(r.total_time);
      build.push_back(r.build_time);
      iters.push_back(r.qp_iterations);
      factors.push_back(r.qp_factorizations);
      polished += r.qp_polished ? 1 : 0;
      setup.push_back(mpc.last_qp_result().setup_time);
      if (r.status == spot_control::MpcStatus::kInaccurate) ++inaccurate;
      if (!r.is_success()) ++failed;
    }
  }
  const double period = 1.0 / rate;
  std::printf("centroidal MPC: horizon %d x %.3f s, %zu solves along a %d-step crawl (%.1f s), "
              "rate %.0f Hz (period %.1f ms)\n",
              static_cast<int>(horizon), dt, wall.size(), static_cast<int>(steps), ref.end_time() - ref.start_time(), rate, 1e3 * period);
  std::printf("  wall ms: median %.3f  p90 %.3f  p99 %.3f  max %.3f   (build median %.3f)\n",
              1e3 * Quantile(wall, 0.5), 1e3 * Quantile(wall, 0.9), 1e3 * Quantile(wall, 0.99),
              1e3 * Quantile(wall, 1.0), 1e3 * Quantile(build, 0.5));
  std::printf("  cpu  ms: median %.3f  p90 %.3f  p99 %.3f  max %.3f\n", 1e3 * Quantile(cpu, 0.5),
              1e3 * Quantile(cpu, 0.9), 1e3 * Quantile(cpu, 0.99), 1e3 * Quantile(cpu, 1.0));
  std::printf("  QP iterations: median %.0f  p99 %.0f  max %.0f; factorizations median %.0f max %.0f; "
              "QP setup (scaling + first factor) median %.3f ms; inaccurate %d, failed %d\n",
              Quantile(iters, 0.5), Quantile(iters, 0.99), Quantile(iters, 1.0), Quantile(factors, 0.5),
              Quantile(factors, 1.0), 1e3 * Quantile(setup, 0.5), inaccurate, failed);
  std::printf("  polished %d of %zu\n", polished, wall.size());
  std::printf("  rate allowed by the cpu p99: %.0f Hz; p99 below the period: %s\n",
              1.0 / Quantile(cpu, 0.99), Quantile(cpu, 0.99) < period ? "yes" : "no");
  return failed == 0 ? 0 : 1;
}

// spot_pipeline_fields: the pipeline's success benchmark on random stepping-stone fields, with
// either reference tracker. Fields exactly as spot_sim_fields (both use spot_sim/benchmark_field.h):
// terrain_io::GenerateGridTerrain, column 0 replaced by a start platform, plan and gait on the
// stones shrunk by --plan-shrink (GCS optima lie on stone edges), the pipeline's recommended
// planner options; then the reference (spot_wbc per step -> JointTrajectoryFromWbc, or
// spot_control::TrajectoryFromGait) and a Bullet run on the full-size stones.
//   spot_pipeline_fields [--tracker wbc|gait] [--seeds 1..30] [grid options as spot_sim_fields]
//   spot_pipeline_fields --default-terrain [--tracker wbc] -v --trace 0.05   # diagnostics
// One line per field, then: arrived N / M, median landing error, real-time factor (simulated
// time per CPU second of the simulation), WBC CPU time per step. Exit 0 iff >= 90 % of the
// simulated fields arrived, 3 otherwise, 2 on bad arguments.
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <footstep_planner/planner.h>
#include <spot_io/cpu_time.h>
#include <spot_io/stats.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/gait.h>
#include <spot_kinematics/kinematics.h>
#include <spot_sim/benchmark_field.h>
#include "spot_pipeline/pair_plan.h"
#include <spot_control/feedforward.h>
#include <spot_control/gait_trajectory.h>
#include <spot_sim/runner.h>
#include <spot_sim/simulator.h>
#include <spot_wbc/gait_input.h>
#include <spot_wbc/trajectory.h>
#include <terrain_io/terrain.h>
#include <terrain_io/terrain_generator.h>

#include "spot_pipeline/pipeline.h"
#include "spot_pipeline/wbc_to_sim.h"

namespace {

using spot_kinematics::Vector12d;

struct FieldReport {
  int kind = 0;  // 0 no plan, 1 no gait, 2 WBC failed, 3 simulated
  int arrived = 0;
  double sim_time = 0.0, sim_cpu = 0.0;
  double wbc_cpu = 0.0;
  int wbc_steps = 0;
  int n_errors = 0;
};

/// Max |tau_ff| / effort of the reference's static torques (gravity - J^T f at the planned pose).
double PlannedTorqueRatio(const spot_kinematics::Model& model, const spot_control::JointTrajectory& traj,
                          double* t_worst, int* joint_worst) {
  double worst = 0.0;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const Vector12d ff = spot_control::FeedforwardTorque(model, traj.base[i], traj.q[i],
                                                     &traj.contact_force[i], 9.81);
    int j = 0;
    const double r = ff.cwiseAbs().cwiseQuotient(model.effort_limit).maxCoeff(&j);
    if (r > worst) {
      worst = r;
      *t_worst = traj.t[i];
      *joint_worst = j;
    }
  }
  return worst;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_pipeline success benchmark on random stepping-stone fields"};
  std::string seeds_text = "1..30", tracker = "wbc";
  spot_sim::BenchmarkFieldOptions field;  // the fields of spot_sim_fields (spot_sim/benchmark_field.h)
  terrain_io::GridTerrainOptions& grid = field.grid;
  double& plan_shrink = field.plan_shrink;
  double& platform = field.start_platform;
  bool default_terrain = false, verbose = false;
  double trace_dt = 0.0;
  spot_pipeline::PipelineOptions po;
  app.add_option("--tracker", tracker, "reference: wbc (spot_wbc) | gait (spot_sim)")->capture_default_str();
  app.add_option("--seeds", seeds_text, "seeds: a list and ranges, e.g. 1..30 or 1,4,7..9")->capture_default_str();
  app.add_option("--rows", grid.rows)->capture_default_str();
  app.add_option("--cols", grid.cols)->capture_default_str();
  app.add_option("--stone-size", grid.stone_size)->capture_default_str();
  app.add_option("--gap", grid.gap)->capture_default_str();
  app.add_option("--rotation-deg", grid.max_rotation_deg)->capture_default_str();
  app.add_option("--jitter", grid.size_jitter)->capture_default_str();
  app.add_option("--plan-shrink", plan_shrink, "m: plan and gait on the stones shrunk by this")->capture_default_str();
  app.add_option("--start-platform", platform, "m: start stone reaching this far back")->capture_default_str();
  app.add_flag("--default-terrain", default_terrain,
               "instead of fields: terrain_io::DefaultTerrain(), unshrunk (as spot_pipeline)");
  app.add_option("--knots", po.wbc.knots)->capture_default_str();
  app.add_option("--duration", po.wbc.duration)->capture_default_str();
  app.add_option("--liftoff-knot", po.wbc.liftoff_knot, "WBC: swing foot in the air from this knot")->capture_default_str();
  app.add_flag("--rest-at-ends,!--no-rest-at-ends", po.wbc.rest_at_ends)->capture_default_str();
  app.add_option("--landing-knots", po.wbc.landing_knots)->capture_default_str();
  app.add_option("--force-weight", po.wbc.weights.force)->capture_default_str();
  app.add_option("--torque-limit", po.wbc.torque_limit_ratio,
                 "WBC: stance legs' static joint torques within this x effort (<= 0: off)")->capture_default_str();
  app.add_flag("--hold-last-forces,!--no-hold-last-forces", po.wbc_hold_last_forces,
               "WBC reference: knot N-2's forces over each step's last interval")->capture_default_str();
  app.add_option("--com-margin", po.wbc.com_margin, "WBC CoM margin in the support polygon")->capture_default_str();
  app.add_flag("--posture,!--no-posture", po.control.posture.enabled)->capture_default_str();
  app.add_option("--posture-blend", po.control.posture.blend_time)->capture_default_str();
  app.add_flag("-v,--verbose", verbose, "per-step WBC lines, planned torques, footholds");
  app.add_option("--trace", trace_dt, "print the state every this many seconds");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  po.tracker = tracker;
  try {
    spot_pipeline::CheckPipelineOptions(po);
  } catch (const std::exception& e) {
    std::cerr << "spot_pipeline_fields: " << e.what() << "\n";
    return 2;
  }
  std::vector<std::uint64_t> seeds;
  if (default_terrain) {
    seeds = {0};
  } else if (!spot_sim::ParseSeedList(seeds_text, &seeds)) {
    std::cerr << "spot_pipeline_fields: bad --seeds '" << seeds_text << "'\n";
    return 2;
  }
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();

  int simulated = 0, arrived = 0, no_plan = 0, no_gait = 0, wbc_failed = 0;
  std::vector<double> landing;
  double sim_total = 0.0, sim_cpu_total = 0.0, wbc_cpu_total = 0.0;
  int wbc_steps_total = 0;
  std::printf("%6s %5s %7s %-8s %8s %8s %6s %7s %6s  %s\n", "seed", "steps", "stances", "status",
              "med_err", "max_err", "rtf", "wbc_ms", "tauff", "reason");
  for (const std::uint64_t seed : seeds) {
    // One child process per field: a crash or a leak in one field (Bullet, Ipopt) cannot take
    // the others with it, and each line is reproducible on its own (--seeds N). (It was added
    // when PlanFootsteps depended on the plans made before it in the process; fixed since, see
    // footstep_planner's PlansDoNotDependOnEarlierPlans test.)
    std::fflush(stdout);
    int fds[2];
    if (pipe(fds) != 0) return 1;
    const pid_t pid = fork();
    if (pid < 0) return 1;
    if (pid > 0) {
      close(fds[1]);
      FieldReport rep;
      std::vector<double> errs;
      int wstatus = 0;
      if (!spot_sim::ReceiveFieldReport(fds[0], pid, &rep, &errs, &wstatus)) {
        std::printf("%6llu crashed (status %d)\n", static_cast<unsigned long long>(seed), wstatus);
        ++no_gait;
        continue;
      }
      wbc_cpu_total += rep.wbc_cpu;
      wbc_steps_total += rep.wbc_steps;
      if (rep.kind == 0) ++no_plan;
      if (rep.kind == 1) ++no_gait;
      if (rep.kind == 2) ++wbc_failed;
      if (rep.kind == 3) {
        ++simulated;
        arrived += rep.arrived;
        sim_total += rep.sim_time;
        sim_cpu_total += rep.sim_cpu;
        landing.insert(landing.end(), errs.begin(), errs.end());
      }
      continue;
    }
    close(fds[0]);
    auto finish = [&](const FieldReport& rep, const std::vector<double>& errs) {
      spot_sim::SendFieldReportAndExit(fds[1], rep, errs);
    };
    const auto sd = static_cast<unsigned long long>(seed);
    terrain_io::Terrain terrain, plan_terrain;
    try {
      if (default_terrain) {
        terrain = terrain_io::DefaultTerrain();
        plan_terrain = terrain;
      } else {
        spot_sim::BenchmarkField f = spot_sim::MakeBenchmarkField(field, seed);
        terrain = std::move(f.terrain);
        plan_terrain = std::move(f.plan_terrain);
      }
    } catch (const std::exception& e) {
      std::printf("%6llu terrain: %s\n", sd, e.what());
      finish({}, {});
    }
    const footstep_planner::FootstepPlan fp = footstep_planner::PlanFootsteps(plan_terrain, po.planner);
    if (!fp.is_success()) {
      std::printf("%6llu no plan: %s\n", sd, fp.message.c_str());
      finish({}, {});
    }
    const spot_kinematics::PairPlan plan = spot_pipeline::ToPairPlan(fp, plan_terrain);
    const spot_kinematics::GaitResult gait =
        spot_kinematics::BuildGait(model, plan, spot_kinematics::FromTerrainIo(plan_terrain), po.gait);
    const std::size_t n_steps = plan.steps.empty() ? 0 : plan.steps.size() - 1;
    if (!gait.is_success()) {
      std::printf("%6llu %5zu no gait: %s\n", sd, n_steps, gait.message.c_str());
      FieldReport rep;
      rep.kind = 1;
      finish(rep, {});
    }
    FieldReport rep;
    spot_control::JointTrajectory traj;
    if (tracker == "wbc") {
      const std::vector<spot_wbc::StepSpec> specs = spot_wbc::StepsFromStances(gait.stances);
      const double c0 = spot_io::ThreadCpuSeconds();
      const spot_wbc::GaitPlanResult wbc = spot_wbc::PlanGaitTrajectory(
          model, specs, po.wbc, [&](int k, int n, const spot_wbc::StepResult& s) {
            if (verbose || !s.is_success()) {
              std::printf("   wbc step %d/%d %s: %s, %d iterations, %.0f ms\n", k + 1, n,
                          std::string(spot_kinematics::LegName(specs[static_cast<std::size_t>(k)].swing)).c_str(),
                          s.is_success() ? "success" : s.message().c_str(), s.iterations, s.total_ms);
            }
          });
      rep.wbc_cpu = spot_io::ThreadCpuSeconds() - c0;
      rep.wbc_steps = static_cast<int>(specs.size());
      if (!wbc.all_success()) {
        std::printf("%6llu %5zu %7zu %-8s %d of %zu WBC steps failed\n", sd, n_steps,
                    gait.stances.size(), "wbc_fail", wbc.failures(), specs.size());
        rep.kind = 2;
        finish(rep, {});
      }
      if (verbose) {
        // The WBC's own knots: times, vertical forces and static torques (gravity - J^T f).
        for (std::size_t k = 0; k < wbc.steps.size(); ++k) {
          std::printf("   step %zu (%s) start %.2f\n", k + 1,
                      std::string(spot_kinematics::LegName(specs[k].swing)).c_str(), wbc.step_start[k]);
          for (const auto& kn : wbc.steps[k].solution.knots) {
            Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
            base.linear() = kn.orientation.toRotationMatrix();
            base.translation() = kn.position;
            const Vector12d ff = spot_control::FeedforwardTorque(model, base, kn.joints, &kn.force, 9.81);
            int j = 0;
            const double rr = ff.cwiseAbs().cwiseQuotient(model.effort_limit).maxCoeff(&j);
            std::printf("     t %.3f fz %4.0f %4.0f %4.0f %4.0f sum %4.0f tau %.2f (%s) com (%.3f %.3f %.3f)\n",
                        kn.t, kn.force[0].z(), kn.force[1].z(), kn.force[2].z(), kn.force[3].z(),
                        kn.force[0].z() + kn.force[1].z() + kn.force[2].z() + kn.force[3].z(), rr,
                        model.joint_names[static_cast<std::size_t>(j)].c_str(), kn.com.x(), kn.com.y(), kn.com.z());
          }
        }
      }
      traj = spot_pipeline::JointTrajectoryFromWbc(wbc, spot_wbc::DenseReference(model, wbc, po.wbc_rate_hz),
                                                  po.wbc_hold_last_forces);
    } else {
      traj = spot_control::TrajectoryFromGait(model, gait.stances, po.gait_trajectory);
    }
    double t_worst = 0.0;
    int j_worst = 0;
    const double tau_ratio = PlannedTorqueRatio(model, traj, &t_worst, &j_worst);
    if (verbose) {
      std::printf("   planned static torque: max %.2f x effort at t %.2f (%s)\n", tau_ratio, t_worst,
                  model.joint_names[static_cast<std::size_t>(j_worst)].c_str());
      for (const auto& f : traj.footholds) {
        std::printf("     touchdown %s at %.2f\n", std::string(spot_kinematics::LegName(f.leg)).c_str(), f.touchdown_time);
      }
    }
    spot_sim::SimOptions so = po.sim;
    spot_sim::Simulator sim(terrain.stones, so);
    spot_sim::RunOptions run = po.run;
    run.goal_polygon = terrain.goal;
    const double c0 = spot_io::ThreadCpuSeconds();
    const spot_sim::RunResult r = spot_sim::RunTrajectory(sim, traj, run, po.control);
    rep.sim_cpu = spot_io::ThreadCpuSeconds() - c0;
    rep.sim_time = r.sim_time;
    rep.kind = 3;
    rep.arrived = r.is_success() ? 1 : 0;
    std::vector<double> errs;
    for (const auto& f : r.footholds) errs.push_back(f.error);
    std::printf("%6llu %5zu %7zu %-8s %8.4f %8.4f %6.1f %7.0f %6.2f  %s\n", sd, n_steps,
                gait.stances.size(), spot_sim::ToString(r.status), (errs.empty() ? 0.0 : spot_io::Median(errs)), r.max_landing_error,
                r.sim_time / rep.sim_cpu, rep.wbc_steps > 0 ? 1e3 * rep.wbc_cpu / rep.wbc_steps : 0.0,
                tau_ratio, r.failure_reason.c_str());
    if (trace_dt > 0) {
      spot_kinematics::Data d(model);
      const long every = std::max(1L, std::lround(trace_dt * run.log_rate));
      for (std::size_t i = 0; i < r.log.size(); i += static_cast<std::size_t>(every)) {
        const spot_sim::LogRow& row = r.log[i];
        const spot_control::TrajectorySample ref = traj.sample(row.t);
        const Eigen::Vector3d com = spot_kinematics::CenterOfMass(model, d, row.base, row.q);
        const Eigen::Vector3d com_ref = spot_kinematics::CenterOfMass(model, d, *ref.base, ref.q);
        const Eigen::Vector3d e = row.base.translation() - ref.base->translation();
        const Eigen::Matrix3d Rb = row.base.linear();
        const Eigen::Matrix3d Rr = ref.base->linear();
        std::printf("  t %5.2f contact %d%d%d%d ref %d%d%d%d base err (%+.3f %+.3f %+.3f) rp (%+.3f %+.3f) ref rp (%+.3f %+.3f) com (%.3f %.3f) ref (%.3f %.3f)\n",
                    row.t, row.contact[0], row.contact[1], row.contact[2], row.contact[3],
                    (*ref.in_contact)[0], (*ref.in_contact)[1], (*ref.in_contact)[2], (*ref.in_contact)[3],
                    e.x(), e.y(), e.z(), std::atan2(Rb(2, 1), Rb(2, 2)), -std::asin(std::clamp(Rb(2, 0), -1.0, 1.0)),
                    std::atan2(Rr(2, 1), Rr(2, 2)), -std::asin(std::clamp(Rr(2, 0), -1.0, 1.0)),
                    com.x(), com.y(), com_ref.x(), com_ref.y());
        const Vector12d ff = spot_control::FeedforwardTorque(model, *ref.base, ref.q, &*ref.contact_force, 9.81);
        const Vector12d qe = ref.q - row.q;
        std::printf("     tau/eff");
        for (int j = 0; j < 12; ++j) std::printf(" %+.2f", row.tau(j) / model.effort_limit(j));
        std::printf("\n     ff/eff ");
        for (int j = 0; j < 12; ++j) std::printf(" %+.2f", ff(j) / model.effort_limit(j));
        std::printf("\n     q err  ");
        for (int j = 0; j < 12; ++j) std::printf(" %+.2f", qe(j));
        std::printf("\n     fz meas/ref");
        for (int l = 0; l < 4; ++l) {
          const auto L = static_cast<std::size_t>(l);
          std::printf(" %4.0f/%4.0f", row.foot_force[L].z(), (*ref.contact_force)[L].z());
        }
        std::printf("\n     feet  ");
        for (int l = 0; l < 4; ++l) std::printf(" (%.3f %.3f %.3f)", row.feet[l].x(), row.feet[l].y(), row.feet[l].z());
        std::printf("\n");
      }
    }
    if (verbose) {
      for (const auto& f : r.footholds) {
        std::printf("        stance %2d %-12s err %.4f planned (%.3f %.3f) t %.2f%s\n", f.stance_index,
                    std::string(spot_kinematics::LegName(f.leg)).c_str(), f.error, f.planned.x(),
                    f.planned.y(), f.planned_time, f.in_contact ? "" : " NO CONTACT");
      }
    }
    finish(rep, errs);
  }
  const double med = (landing.empty() ? 0.0 : spot_io::Median(landing));
  const double rtf = sim_cpu_total > 0 ? sim_total / sim_cpu_total : 0.0;
  std::printf(
      "tracker %s, fields %zu: no plan %d, no gait %d, WBC failed %d; arrived %d / %d simulated "
      "(%d / %zu of all fields)\nmedian landing error %.4f m over %zu footholds; real-time factor "
      "%.1f (%.1f s simulated in %.1f s CPU)",
      tracker.c_str(), seeds.size(), no_plan, no_gait, wbc_failed, arrived, simulated, arrived,
      seeds.size(), med, landing.size(), rtf, sim_total, sim_cpu_total);
  if (wbc_steps_total > 0) {
    std::printf("; WBC %.0f ms CPU per step (%d steps, %.1f s CPU)", 1e3 * wbc_cpu_total / wbc_steps_total,
                wbc_steps_total, wbc_cpu_total);
  }
  std::printf("\n");
  const double rate = seeds.empty() ? 0.0 : static_cast<double>(arrived) / static_cast<double>(seeds.size());
  return rate >= 0.9 ? 0 : 3;
}

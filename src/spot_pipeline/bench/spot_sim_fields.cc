// spot_sim_fields: the success benchmark. For each seed, a random stepping-stone field
// (terrain_io::GenerateGridTerrain), a GCS footstep plan (footstep_planner::PlanFootsteps), a
// crawl gait (spot_kinematics::BuildGait), the gait trajectory (spot_sim::TrajectoryFromGait) and
// a Bullet run (spot_sim::RunTrajectory) on the full-size stones; prints one line per field and
// the success rate, the median landing error and the real-time factor (simulated time per CPU
// second of this thread, i.e. on one core).
//   spot_sim_fields [--seeds 1..30] [--rows 2 --cols 6 --stone-size 0.3 --gap 0.08
//                   --rotation-deg 10 --jitter 0.1] [--plan-shrink 0.05] [--lr-margin 0.2]
//                   [--iterations N --mode implicit|explicit --no-balance ...] [-v]
//   spot_sim_fields --flat 8 --step 0.2   # a straight walk on flat ground instead
//   spot_sim_fields --gait gait.json --terrain T.json -v --trace 0.04   # replay a gait file
// Exit code 0 if every target is met (success >= 90 %, median landing error <= 3 cm,
// real-time factor >= 20), 3 otherwise, 2 on bad arguments.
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
#include <spot_kinematics/straight_plan.h>
#include <spot_kinematics/kinematics.h>
#include <terrain_io/terrain.h>
#include <terrain_io/terrain_file.h>
#include <terrain_io/terrain_generator.h>

#include <spot_sim/benchmark_field.h>
#include "spot_pipeline/pair_plan.h"
#include <spot_control/feedforward.h>
#include <spot_control/gait_trajectory.h>
#include <spot_sim/runner.h>
#include <spot_sim/sim_io.h>
#include <spot_sim/simulator.h>

namespace {

using namespace spot_sim;
using spot_control::GaitTrajectoryOptions;
using spot_control::GaitTrajectoryStats;
using spot_control::TrajectoryFromGait;

struct FieldReport {
  int kind = 0;  // 0 no plan, 1 no gait, 2 simulated
  int arrived = 0;
  double sim_time = 0.0, cpu_time = 0.0;
  int n_errors = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_sim success benchmark on random stepping-stone fields"};
  std::string seeds_text = "1..30", mode = "implicit";
  BenchmarkFieldOptions field;  // the grid, plan shrink and start platform shared with spot_pipeline_fields
  terrain_io::GridTerrainOptions& grid = field.grid;
  double& plan_shrink = field.plan_shrink;
  double& platform = field.start_platform;
  double lr_margin = 0.3;
  int flat_steps = 0;
  std::string gait_file, terrain_file;
  double flat_step = 0.2;
  footstep_planner::PlannerOptions po;
  spot_kinematics::GaitOptions gopt;
  GaitTrajectoryOptions to;
  SimOptions so;
  spot_control::TrackerOptions tro;
  RunOptions ro;
  bool verbose = false;
  double trace_dt = 0.0;
  app.add_option("--seeds", seeds_text, "seeds: a list and ranges, e.g. 1..30 or 1,4,7..9")
      ->capture_default_str();
  app.add_option("--rows", grid.rows)->capture_default_str();
  app.add_option("--cols", grid.cols)->capture_default_str();
  app.add_option("--stone-size", grid.stone_size)->capture_default_str();
  app.add_option("--gap", grid.gap)->capture_default_str();
  app.add_option("--rotation-deg", grid.max_rotation_deg)->capture_default_str();
  app.add_option("--jitter", grid.size_jitter)->capture_default_str();
  app.add_option("--missing", grid.missing_probability)->capture_default_str();
  app.add_option("--plan-shrink", plan_shrink,
                 "m: plan and gait on the stones shrunk by this (terrain_io::ShrinkTerrain), "
                 "simulate on the full stones")
      ->capture_default_str();
  app.add_option("--start-platform", platform,
                 "m: column 0 becomes one start stone this much longer to the back (room for the "
                 "hind feet), the front feet start on it at y = +-0.165; 0: the raw grid")
      ->capture_default_str();
  app.add_option("--lr-margin", lr_margin, "planner left-right margin (heading +x), <0: off")
      ->capture_default_str();
  app.add_option("--step", po.step, "planner max step (and --flat step length)")->capture_default_str();
  app.add_option("--com-margin", gopt.com_margin, "gait CoM margin in the support triangle (m)")
      ->capture_default_str();
  app.add_option("--flat", flat_steps, "instead of fields: one straight walk of N steps on flat ground");
  app.add_option("--flat-step", flat_step, "step length of --flat (m)")->capture_default_str();
  app.add_option("--gait", gait_file, "instead of fields: replay this gait.json (spot_gait / "
                 "spot_pipeline) on --terrain (diagnostics, e.g. with -v --trace)");
  app.add_option("--terrain", terrain_file, "terrain JSON of --gait");
  app.add_option("--iterations", so.world.solver_iterations)->capture_default_str();
  app.add_flag("--posture,!--no-posture", tro.posture.enabled, "body-posture feedback")->capture_default_str();
  app.add_option("--posture-gain", tro.posture.gain)->capture_default_str();
  app.add_flag("--posture-swing,!--no-posture-swing", tro.posture.swing)->capture_default_str();
  app.add_option("--posture-blend", tro.posture.blend_time)->capture_default_str();
  app.add_flag("--search-support,!--no-search-support", to.search_support, "support pose search")->capture_default_str();
  app.add_option("--support-com-margin", to.support_com_margin)->capture_default_str();
  app.add_option("--dt", so.world.time_step, "physics time step (s)")->capture_default_str();
  app.add_option("--warmstarting", so.world.warmstarting)->capture_default_str();
  app.add_option("--articulated-warmstarting", so.world.articulated_warmstarting)->capture_default_str();
  app.add_option("--contact-erp", so.world.contact_erp)->capture_default_str();
  app.add_option("--residual", so.world.residual_threshold)->capture_default_str();
  app.add_option("--mode", mode, "PD integration: implicit | explicit")->capture_default_str();
  app.add_option("--kp", tro.kp)->capture_default_str();
  app.add_option("--kd", tro.kd)->capture_default_str();
  app.add_flag("-v,--verbose", verbose, "one line per foothold too");
  app.add_option("--trace", trace_dt, "print the state every this many seconds (diagnostics)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  std::vector<std::uint64_t> seeds;
  if (!gait_file.empty() && terrain_file.empty()) {
    std::cerr << "spot_sim_fields: --gait needs --terrain\n";
    return 2;
  }
  if (flat_steps > 0 || !gait_file.empty()) {
    seeds = {0};
  } else if (!ParseSeedList(seeds_text, &seeds)) {
    std::cerr << "spot_sim_fields: bad --seeds '" << seeds_text << "'\n";
    return 2;
  }
  if (mode != "implicit" && mode != "explicit") {
    std::cerr << "spot_sim_fields: --mode must be implicit or explicit\n";
    return 2;
  }
  so.servo.mode = mode == "implicit" ? PdMode::kImplicit : PdMode::kExplicit;
  if (lr_margin >= 0) po.lr_margin = lr_margin;
  po.heading = footstep_planner::Heading::kPlusX;
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();

  int simulated = 0, arrived = 0, no_plan = 0, no_gait = 0;
  std::vector<double> landing, field_medians;
  double sim_total = 0.0, cpu_total = 0.0;
  std::printf("%6s %5s %7s %-8s %8s %8s %6s  %s\n", "seed", "steps", "stances", "status",
              "med_err", "max_err", "rtf", "reason");
  for (const std::uint64_t seed : seeds) {
    // Each field runs in a child process: a crash or a leak in one field cannot take the others
    // with it, and every line is reproducible by itself (--seeds N). (It was added when
    // PlanFootsteps depended on the plans made before it in the process; fixed since, see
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
      if (!ReceiveFieldReport(fds[0], pid, &rep, &errs, &wstatus)) {
        std::printf("%6llu crashed (status %d)\n", static_cast<unsigned long long>(seed), wstatus);
        ++no_gait;
        continue;
      }
      if (rep.kind == 0) ++no_plan;
      if (rep.kind == 1) ++no_gait;
      if (rep.kind == 2) {
        ++simulated;
        arrived += rep.arrived;
        sim_total += rep.sim_time;
        cpu_total += rep.cpu_time;
        landing.insert(landing.end(), errs.begin(), errs.end());
      }
      continue;
    }
    close(fds[0]);
    auto finish = [&](int kind, int ok, double sim_time, double cpu_time, const std::vector<double>& errs) {
      SendFieldReportAndExit(fds[1], FieldReport{kind, ok, sim_time, cpu_time, 0}, errs);
    };
    terrain_io::Terrain terrain, plan_terrain;
    spot_kinematics::PairPlan plan;
    if (!gait_file.empty()) {
      // terrain and gait are read below
    } else if (flat_steps > 0) {
      terrain.stones.emplace_back("ground", std::vector<Eigen::Vector2d>{{-1.5, -1.0}, {6.0, -1.0},
                                                                         {6.0, 1.0}, {-1.5, 1.0}},
                                  0.0);
      plan_terrain = terrain;
      plan = spot_kinematics::StraightPairPlan(flat_steps, flat_step);
    } else {
      try {
        BenchmarkField f = MakeBenchmarkField(field, seed);
        terrain = std::move(f.terrain);
        plan_terrain = std::move(f.plan_terrain);
      } catch (const std::exception& e) {
        std::printf("%6llu terrain: %s\n", static_cast<unsigned long long>(seed), e.what());
        finish(0, 0, 0, 0, {});
      }
      const footstep_planner::FootstepPlan fp = footstep_planner::PlanFootsteps(plan_terrain, po);
      if (!fp.is_success()) {
        std::printf("%6llu no plan: %s\n", static_cast<unsigned long long>(seed), fp.message.c_str());
        finish(0, 0, 0, 0, {});
      }
      plan = spot_pipeline::ToPairPlan(fp, plan_terrain);
    }
    spot_kinematics::GaitResult gait;
    if (!gait_file.empty()) {
      try {
        terrain = terrain_io::LoadTerrainFile(terrain_file);
        gait.stances = spot_kinematics::LoadGait(gait_file, &model);
        gait.status = spot_kinematics::GaitStatus::kSuccess;
      } catch (const std::exception& e) {
        gait.message = e.what();
      }
    } else {
      gait = spot_kinematics::BuildGait(model, plan, spot_kinematics::FromTerrainIo(plan_terrain), gopt);
    }
    if (!gait.is_success()) {
      std::printf("%6llu %5zu no gait: %s\n", static_cast<unsigned long long>(seed),
                  plan.steps.empty() ? 0 : plan.steps.size() - 1, gait.message.c_str());
      finish(1, 0, 0, 0, {});
    }
    if (verbose) {
      for (const auto& st : gait.stances) {
        std::printf("   %-12s", st.swing ? std::string(spot_kinematics::LegName(*st.swing)).c_str() : "start");
        for (const auto& f : st.feet) std::printf(" (%.3f %.3f)", f.x(), f.y());
        if (st.support) std::printf(" body (%.3f %.3f) margin %.3f", st.support->body.xyz.x(), st.support->body.xyz.y(), st.support->margin);
        std::printf("\n");
      }
    }
    double min_margin = 1.0;
    for (const auto& st : gait.stances) {
      if (st.support) min_margin = std::min(min_margin, st.support->margin);
    }
    GaitTrajectoryStats tstats;
    const JointTrajectory traj = TrajectoryFromGait(model, gait.stances, to, &tstats);
    if (verbose) {
      std::printf("   support poses: min CoM margin %.3f m, min leg margin %.3f rad, max torque ratio %.2f\n",
                  tstats.min_support_com_margin, tstats.min_support_leg_margin, tstats.max_support_torque_ratio);
      double worst = 0.0, t_worst = 0.0;
      for (std::size_t i = 0; i < traj.size(); ++i) {
        const Vector12d ff = spot_control::FeedforwardTorque(model, traj.base[i], traj.q[i], &traj.contact_force[i], 9.81);
        const double rr = ff.cwiseAbs().cwiseQuotient(model.effort_limit).maxCoeff();
        if (rr > worst) { worst = rr; t_worst = traj.t[i]; }
      }
      std::printf("   planned static torque: max ratio %.2f at t %.2f\n", worst, t_worst);
      {
        const TrajectorySample smp = traj.sample(t_worst);
        const Vector12d ff = spot_control::FeedforwardTorque(model, *smp.base, smp.q, &*smp.contact_force, 9.81);
        spot_kinematics::Data d(model);
        const Eigen::Vector3d com = spot_kinematics::CenterOfMass(model, d, *smp.base, smp.q);
        const auto& fp = spot_kinematics::FootPositions(model, d, *smp.base, smp.q);
        std::printf("     com (%.3f %.3f %.3f)\n", com.x(), com.y(), com.z());
        for (int l = 0; l < 4; ++l) {
          const auto& f = (*smp.contact_force)[static_cast<std::size_t>(l)];
          std::printf("     leg %d foot (%.3f %.3f %.3f) f (%.1f %.1f %.1f) tau (%.1f %.1f %.1f)\n", l, fp[l].x(), fp[l].y(), fp[l].z(), f.x(), f.y(), f.z(), ff(3*l), ff(3*l+1), ff(3*l+2));
        }
      }
      for (const auto& f : traj.footholds) std::printf("     touchdown %s at %.2f\n", std::string(spot_kinematics::LegName(f.leg)).c_str(), f.touchdown_time);
    }
    if (verbose) {
      double h = 0.0;
      for (std::size_t i = 0; i < traj.size(); ++i) {
        h += traj.q[i].sum() * static_cast<double>(i % 97) + traj.contact_force[i][0].sum() + traj.contact_force[i][3].sum();
      }
      double hp = 0.0, hg = 0.0;
      for (const auto& st : plan.steps) hp += st.left.sum() * 3 + st.right.sum();
      for (const auto& st : gait.stances) {
        hg += st.q.sum() + st.body.xyz.sum();
        if (st.support) hg += st.support->body.xyz.sum() + st.support->q_liftoff.sum();
      }
      std::printf("   plan checksum %.12g gait checksum %.12g trajectory checksum %.12g\n", hp, hg, h);
    }
    Simulator sim(terrain.stones, so);
    RunOptions run = ro;
    run.goal_polygon = flat_steps > 0 && gait_file.empty() ? std::vector<Eigen::Vector2d>{} : terrain.goal;
    const double c0 = spot_io::ThreadCpuSeconds();
    const RunResult r = RunTrajectory(sim, traj, run, tro);
    const double cpu = spot_io::ThreadCpuSeconds() - c0;
    std::vector<double> errs;
    for (const auto& f : r.footholds) errs.push_back(f.error);
    std::printf("%6llu %5zu %7zu %-8s %8.4f %8.4f %6.1f tau %.2f %s (gait margin %.3f)\n",
                static_cast<unsigned long long>(seed), plan.steps.empty() ? 0 : plan.steps.size() - 1, gait.stances.size(),
                ToString(r.status), (errs.empty() ? 0.0 : spot_io::Median(errs)), r.max_landing_error, r.sim_time / cpu, r.max_torque_ratio,
                r.failure_reason.c_str(), min_margin);
    if (trace_dt > 0) {
      spot_kinematics::Data d(model);
      const long every = std::max(1L, std::lround(trace_dt * 100));
      for (std::size_t i = 0; i < r.log.size(); i += static_cast<std::size_t>(every)) {
        const LogRow& row = r.log[i];
        const TrajectorySample ref = traj.sample(row.t);
        const Eigen::Vector3d com = spot_kinematics::CenterOfMass(model, d, row.base, row.q);
        const Eigen::Vector3d com_ref = spot_kinematics::CenterOfMass(model, d, *ref.base, ref.q);
        const Eigen::Vector3d e = row.base.translation() - ref.base->translation();
        const Eigen::Matrix3d Rb = row.base.linear();
        const Eigen::Vector3d rpy(std::atan2(Rb(1, 0), Rb(0, 0)), -std::asin(std::clamp(Rb(2, 0), -1.0, 1.0)),
                                  std::atan2(Rb(2, 1), Rb(2, 2)));  // yaw, pitch, roll
        std::printf("  t %5.2f contact %d%d%d%d ref %d%d%d%d base err (%+.3f %+.3f %+.3f) ypr (%+.3f %+.3f %+.3f) com (%.3f %.3f) ref (%.3f %.3f)\n",
                    row.t, row.contact[0], row.contact[1], row.contact[2], row.contact[3],
                    (*ref.in_contact)[0], (*ref.in_contact)[1], (*ref.in_contact)[2], (*ref.in_contact)[3],
                    e.x(), e.y(), e.z(), rpy.x(), rpy.y(), rpy.z(), com.x(), com.y(), com_ref.x(), com_ref.y());
        const Vector12d ff = spot_control::FeedforwardTorque(model, row.base, row.q, &*ref.contact_force, 9.81);
        int jm = 0;
        double rm = 0;
        for (int j = 0; j < 12; ++j) {
          const double rr = std::abs(ff(j)) / model.effort_limit(j);
          if (rr > rm) { rm = rr; jm = j; }
        }
        std::printf("         ff max %.2f at %s", rm, model.joint_names[static_cast<std::size_t>(jm)].c_str());
        const Vector12d qe = ref.q - row.q;
        int je = 0;
        qe.cwiseAbs().maxCoeff(&je);
        std::printf(" q err %+.3f at %s", qe(je), model.joint_names[static_cast<std::size_t>(je)].c_str());
        int jt = 0;
        const double tr = row.tau.cwiseAbs().cwiseQuotient(model.effort_limit).maxCoeff(&jt);
        std::printf(" tau %.2f at %s", tr, model.joint_names[static_cast<std::size_t>(jt)].c_str());
        if (verbose) {
          std::printf("\n         q err");
          for (int j = 0; j < 12; ++j) std::printf(" %+.3f", qe(j));
          std::printf("\n         tau/eff");
          for (int j = 0; j < 12; ++j) std::printf(" %+.2f", row.tau(j) / model.effort_limit(j));
          std::printf("\n         force");
          for (int l = 0; l < 4; ++l) {
            const auto L = static_cast<std::size_t>(l);
            std::printf(" (%+.0f %+.0f %+.0f | %+.0f %+.0f %+.0f)", row.foot_force[L].x(), row.foot_force[L].y(),
                        row.foot_force[L].z(), (*ref.contact_force)[L].x(), (*ref.contact_force)[L].y(),
                        (*ref.contact_force)[L].z());
          }
          std::printf("\n");
        }
        std::printf("         feet");
        for (int l = 0; l < 4; ++l) std::printf(" (%.3f %.3f %.3f)", row.feet[l].x(), row.feet[l].y(), row.feet[l].z());
        std::printf("\n");
      }
    }
    if (verbose) {
      for (const auto& f : r.footholds) {
        std::printf("        stance %2d %-12s err %.4f (xy %.4f) planned (%.3f %.3f) t %.2f%s\n",
                    f.stance_index, std::string(spot_kinematics::LegName(f.leg)).c_str(), f.error, f.error_xy,
                    f.planned.x(), f.planned.y(), f.planned_time, f.in_contact ? "" : " NO CONTACT");
      }
    }
    finish(2, r.is_success() ? 1 : 0, r.sim_time, cpu, errs);
  }
  const double rate = simulated > 0 ? static_cast<double>(arrived) / simulated : 0.0;
  const double fields = static_cast<double>(seeds.size());
  const double med = landing.empty() ? 0.0 : spot_io::Median(landing);
  const double rtf = cpu_total > 0 ? sim_total / cpu_total : 0.0;
  std::printf(
      "fields %zu: planned+gait %d (no plan %d, no gait %d); arrived %d / %d simulated (%.1f %%; "
      "%.1f %% of all fields)\nmedian landing error %.4f m over %zu footholds; real-time factor "
      "%.1f (%.1f s simulated in %.1f s CPU)\n",
      seeds.size(), simulated, no_plan, no_gait, arrived, simulated, 100.0 * rate,
      100.0 * arrived / fields, med, landing.size(), rtf, sim_total, cpu_total);
  return (rate >= 0.9 && med <= 0.03 && rtf >= 20.0) ? 0 : 3;
}

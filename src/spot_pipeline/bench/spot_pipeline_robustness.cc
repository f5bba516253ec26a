// spot_pipeline_robustness: the whole pipeline (spot_pipeline::RunPipeline: plan, gait, WBC or
// gait reference, Bullet robot with spot_control's tracker) over terrain families x
// perturbations x trackers, one forked child per run, and an arrival table.
//
//   spot_pipeline_robustness [--seeds 1..3] [--families field,narrow,wide,symmetric,heights,
//                            course-L,course-S,course-U]
//                            [--perturbations all|nominal,mu0.5,...] [--trackers wbc,gait] [-v]
//                            (trackers: wbc, gait, wbc+mpc, gait+mpc: the reference, and the
//                            controller's centroidal MPC for the feed-forward forces)
//
// Terrain families: terrain_io::GenerateFamilyTerrain (terrain_io/terrain_family.h, issue 11's
// ranges: field, narrow, wide, symmetric, heights), the family's seed = the bench's seed; and the
// courses that turn (issue 16): course-L, course-S, course-U (terrain_io::GenerateCourseTerrain,
// narrow stones along a centreline, which the plan's lr margin and the gait follow).
// Perturbations: nominal; mu0.5 (the simulator's mu 0.5, the planner's unchanged); payload5,
// payload10 (kg at (0, 0, 0.1) m from the body's CoM, unmodelled); push (100 N lateral, 0.2 s,
// random time); latency (10 ms command latency); noise (encoders 2 mrad / 0.1 rad/s, gyro
// 0.02 rad/s + 0.5 mrad/s bias, accelerometer 0.2 m/s^2 + 0.05 bias); terrain (the planner's
// stones offset by up to 2 cm).
// Exit 0 (a bench: the table is the result), 2 bad arguments.
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spot_io/stats.h>
#include <spot_io/split_list.h>
#include <spot_sim/benchmark_field.h>
#include <spot_sim/cli_options.h>
#include <terrain_io/terrain.h>
#include <terrain_io/terrain_family.h>

#include "spot_pipeline/crawl_cli.h"
#include "spot_pipeline/pipeline.h"

namespace {

namespace fs = std::filesystem;

struct Perturbation {
  std::string name;
  std::string what;
};

std::vector<Perturbation> AllPerturbations() {
  return {{"nominal", "none"},
          {"mu0.5", "simulator mu 0.5 (planner unchanged)"},
          {"payload5", "+5 kg at (0, 0, 0.1) m"},
          {"payload10", "+10 kg at (0, 0, 0.1) m"},
          {"push", "100 N lateral for 0.2 s at a random time"},
          {"latency", "10 ms command latency"},
          {"noise", "encoders 2 mrad, 0.1 rad/s; gyro 0.02 rad/s + 0.5 mrad/s bias; accel 0.2 + 0.05 m/s^2"},
          {"terrain", "planner's stones offset by up to 2 cm"}};
}

void Apply(const std::string& p, std::uint64_t seed, spot_pipeline::PipelineOptions* o) {
  if (p == "mu0.5") o->sim.contact.friction = 0.5;
  if (p == "payload5" || p == "payload10") {
    o->sim.perturbation.payload_mass = p == "payload5" ? 5.0 : 10.0;
    o->sim.perturbation.payload_offset_z = 0.1;
  }
  if (p == "push") {
    o->random_push_force = 100.0;
    o->random_push_duration = 0.2;
    o->random_push_seed = seed;
  }
  if (p == "latency") o->sim.servo.command_latency = 0.010;
  if (p == "noise") {
    auto& s = o->sim.sensors;
    s.encoder_noise = 2e-3;
    s.encoder_velocity_noise = 0.1;
    s.gyro_noise = 0.02;
    s.gyro_bias = 5e-4;
    s.accel_noise = 0.2;
    s.accel_bias = 0.05;
    s.seed = seed;
  }
  if (p == "terrain") {
    o->terrain_error = 0.02;
    o->terrain_error_seed = seed;
  }
}

/// What a child sends back (trivially copyable).
struct RunReport {
  int n_errors = 0;
  int stage = -1;  ///< -1 crashed/terrain, 0 no plan, 1 no gait, 2 trajectory failed, 3 simulated
  int arrived = 0, fell = 0;
  double speed = 0.0, median_landing = 0.0, torque_frac = 0.0, median_slip = 0.0, max_slip = 0.0;
  double friction = 0.0, two_feet = 0.0, est_final = 0.0, est_max = 0.0, sim_time = 0.0;
  double rtf_wall = 0.0, rtf_cpu = 0.0, total_ms = 0.0;
  char reason[200] = {};
};

struct Cell {
  int runs = 0, planned = 0, simulated = 0, arrived = 0;
  std::vector<double> speed, landing, torque, slip, drift;
};

/// Median, 0 for no values (an empty cell prints 0).
double Med(const std::vector<double>& v) { return v.empty() ? 0.0 : spot_io::Median(v); }


}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_pipeline robustness bench: terrain families x perturbations x trackers"};
  std::string seeds_text = "1..3", families_text = "field,narrow,wide,symmetric,heights";
  std::string perturbations_text = "all", trackers_text = "wbc,gait", out_root;
  bool verbose = false;
  spot_pipeline::PipelineOptions base;
  app.add_option("--seeds", seeds_text, "terrain seeds per family, e.g. 1..3")->capture_default_str();
  app.add_option("--families", families_text)->capture_default_str();
  app.add_option("--perturbations", perturbations_text,
                 "all or a list of nominal,mu0.5,payload5,payload10,push,latency,noise,terrain")
      ->capture_default_str();
  app.add_option("--trackers", trackers_text)->capture_default_str();
  app.add_option("--step", base.planner.step, "planner: step [m]")->capture_default_str();
  app.add_option("--sprawl-x", base.planner.sprawl_x)->capture_default_str();
  app.add_option("--sprawl-y", base.planner.sprawl_y)->capture_default_str();
  double lr_margin = base.planner.lr_margin.value_or(0.3);
  app.add_option("--lr-margin", lr_margin, "planner: left-right margin along +x [m]")->capture_default_str();
  app.add_option("--plan-shrink", base.plan_shrink, "m: plan on the stones shrunk by this")->capture_default_str();
  spot_pipeline::AddCrawlCliOptions(app, base);
  spot_sim::AddTrackerCliOptions(app, base.control);
  app.add_option("--out", out_root, "keep every run's files under this directory (default: a temporary one, removed)");
  app.add_flag("-v,--verbose", verbose, "one line per run");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  base.planner.lr_margin = lr_margin;
  try {
    spot_pipeline::CheckPipelineOptions(base);
  } catch (const std::exception& e) {
    std::cerr << "spot_pipeline_robustness: " << e.what() << "\n";
    return 2;
  }
  std::vector<std::uint64_t> seeds;
  if (!spot_sim::ParseSeedList(seeds_text, &seeds)) {
    std::cerr << "spot_pipeline_robustness: bad --seeds '" << seeds_text << "'\n";
    return 2;
  }
  // A terrain family or a course that turns ("course-L"), by name.
  struct Family {
    std::string name;
    std::optional<terrain_io::TerrainFamily> family;
    terrain_io::CourseShape course = terrain_io::CourseShape::kL;
    terrain_io::Terrain Make(std::uint64_t seed) const {
      if (family) {
        terrain_io::TerrainFamilyOptions fo;
        fo.family = *family;
        fo.seed = seed;
        return terrain_io::GenerateFamilyTerrain(fo);
      }
      terrain_io::CourseOptions co;
      co.shape = course;
      co.seed = seed;
      return terrain_io::GenerateCourseTerrain(co);
    }
  };
  std::vector<Family> families;
  for (const std::string& name : spot_io::SplitList(families_text)) {
    const auto f = terrain_io::ParseFamilyName(name);
    const auto c = name.rfind("course-", 0) == 0 ? terrain_io::ParseCourseName(name.substr(7)) : std::nullopt;
    if (!f && !c) {
      std::cerr << "spot_pipeline_robustness: unknown family '" << name
                << "' (field, narrow, wide, symmetric, heights, course-L, course-S, course-U)\n";
      return 2;
    }
    families.push_back({name, f, c.value_or(terrain_io::CourseShape::kL)});
  }
  std::vector<Perturbation> perturbations;
  for (const Perturbation& p : AllPerturbations()) {
    const auto want = spot_io::SplitList(perturbations_text);
    if (perturbations_text == "all" || std::find(want.begin(), want.end(), p.name) != want.end()) {
      perturbations.push_back(p);
    }
  }
  if (perturbations.empty()) {
    std::cerr << "spot_pipeline_robustness: no known perturbation in '" << perturbations_text << "'\n";
    return 2;
  }
  const std::vector<std::string> trackers = spot_io::SplitList(trackers_text);
  for (const std::string& t : trackers) {
    if (t != "wbc" && t != "gait" && t != "wbc+mpc" && t != "gait+mpc") {
      std::cerr << "spot_pipeline_robustness: tracker must be wbc, gait, wbc+mpc or gait+mpc, got '"
                << t << "'\n";
      return 2;
    }
  }
  const bool keep = !out_root.empty();
  if (!keep) out_root = (fs::temp_directory_path() / ("spot_robustness_" + std::to_string(::getpid()))).string();

  std::map<std::string, Cell> cells;  // "family|perturbation|tracker"
  for (const Family& family : families) {
    const std::string& fam_name = family.name;
    for (const Perturbation& pert : perturbations) {
      for (const std::string& tracker : trackers) {
        for (const std::uint64_t seed : seeds) {
          const std::string dir = out_root + "/" + fam_name + "_" + pert.name + "_" + tracker + "_" +
                                  std::to_string(seed);
          std::fflush(stdout);
          int fds[2];
          if (pipe(fds) != 0) return 1;
          const pid_t pid = fork();
          if (pid < 0) return 1;
          if (pid == 0) {
            close(fds[0]);
            RunReport rep;
            try {
              const terrain_io::Terrain terrain = family.Make(seed);
              spot_pipeline::PipelineOptions o = base;
              // "gait+mpc": the gait reference with the centroidal MPC's forces (TrackerOptions::mpc).
              const std::size_t plus = tracker.find("+mpc");
              o.tracker = tracker.substr(0, plus);
              if (plus != std::string::npos) o.control.mpc = true;
              o.terrain_source = fam_name + " seed " + std::to_string(seed);
              Apply(pert.name, seed, &o);
              const spot_pipeline::PipelineResult r = spot_pipeline::RunPipeline(terrain, o, dir);
              rep.stage = r.sim_ran ? 3 : r.failed_stage == "plan" ? 0 : r.failed_stage == "gait" ? 1 : 2;
              rep.arrived = r.arrived ? 1 : 0;
              rep.fell = r.fell ? 1 : 0;
              rep.speed = r.forward_speed;
              rep.median_landing = r.median_landing_error;
              rep.torque_frac = r.torque_limit_fraction;
              rep.median_slip = r.median_slip;
              rep.max_slip = r.max_slip;
              rep.friction = r.max_friction_ratio;
              rep.two_feet = r.time_two_or_fewer_feet;
              rep.est_final = r.estimator_final_position_error;
              rep.est_max = r.estimator_max_position_error;
              rep.sim_time = r.sim_time;
              rep.rtf_wall = r.real_time_factor;
              rep.rtf_cpu = r.real_time_factor_cpu;
              rep.total_ms = r.total_ms;
              std::snprintf(rep.reason, sizeof rep.reason, "%s", r.failure.c_str());
            } catch (const std::exception& e) {
              std::snprintf(rep.reason, sizeof rep.reason, "exception: %s", e.what());
            }
            spot_sim::SendFieldReportAndExit(fds[1], rep, {});
          }
          close(fds[1]);
          RunReport rep;
          std::vector<double> errs;
          int wstatus = 0;
          const bool ok = spot_sim::ReceiveFieldReport(fds[0], pid, &rep, &errs, &wstatus);
          Cell& c = cells[fam_name + "|" + pert.name + "|" + tracker];
          ++c.runs;
          if (ok && rep.stage >= 1) ++c.planned;
          if (ok && rep.stage == 3) {
            ++c.simulated;
            c.arrived += rep.arrived;
            c.torque.push_back(rep.torque_frac);
            c.slip.push_back(rep.max_slip);
            c.drift.push_back(rep.est_final);
            if (rep.arrived) {
              c.speed.push_back(rep.speed);
              c.landing.push_back(rep.median_landing);
            }
          }
          if (verbose) {
            static const char* stages[] = {"no plan", "no gait", "no traj", "sim"};
            std::printf("%-9s %-9s %-4s seed %3llu: %-8s %s speed %.3f m/s land %.1f mm torque@lim %.1f%% "
                        "slip max %.1f mm mu_used %.2f <=2 feet %.2f s drift %.1f mm rtf %.1f/%.1f  %s\n",
                        fam_name.c_str(), pert.name.c_str(), tracker.c_str(),
                        static_cast<unsigned long long>(seed), ok ? (rep.stage >= 0 ? stages[rep.stage] : "error") : "crashed",
                        rep.arrived ? "ARRIVED" : "-------", rep.speed, 1e3 * rep.median_landing,
                        100 * rep.torque_frac, 1e3 * rep.max_slip, rep.friction, rep.two_feet,
                        1e3 * rep.est_final, rep.rtf_wall, rep.rtf_cpu, rep.arrived ? "" : rep.reason);
          }
        }
      }
    }
  }
  if (!keep) fs::remove_all(out_root);

  std::printf("\nplanner: step %.2f, sprawl %.2f x %.2f, lr-margin %.2f, plan shrink %.3f m\n",
              base.planner.step, base.planner.sprawl_x, base.planner.sprawl_y, lr_margin, base.plan_shrink);
  std::printf("%zu seeds per family (%s); arrived / runs, (planned), median speed [m/s] and "
              "median landing error [mm] of the arrived runs; torque@limit = median fraction of "
              "time some joint is at >= 98 %% of its limit; slip = median of the per-run max slip "
              "[mm]; drift = median final estimator position error [mm] (simulated runs)\n\n",
              seeds.size(), seeds_text.c_str());
  std::string preferred;
  for (double m : base.gait.preferred_com_margins) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%.3f", preferred.empty() ? "" : ",", m);
    preferred += buf;
  }
  std::printf("crawl: com-margin %.3f (preferred %s), max-crouch %.3f, support-com-margin %.3f, swing %.2f s x "
              "%.3f m, shift >= %.2f s, pre-swing hold %.2f s, zmp excursion %.3f m, support torque ratio %.2f, "
              "swing clearance %.3f m (bulge <= %.3f m); kp %.0f kd %.0f\n\n",
              base.gait.com_margin, preferred.empty() ? "none" : preferred.c_str(),
              base.gait.max_crouch, base.gait_trajectory.support_com_margin,
              base.gait_trajectory.swing_duration, base.gait_trajectory.swing_height,
              base.gait_trajectory.shift_duration, base.gait_trajectory.pre_swing_hold,
              base.gait_trajectory.zmp_excursion, base.gait_trajectory.support_torque_ratio,
              base.gait_trajectory.swing_clearance, base.gait_trajectory.swing_max_bulge,
              base.control.kp, base.control.kd);
  std::printf("| family | perturbation |");
  for (const auto& t : trackers) std::printf(" %s arrived (planned) | speed | landing | torque@limit | slip | drift |", t.c_str());
  std::printf("\n|---|---|");
  for (std::size_t i = 0; i < trackers.size(); ++i) std::printf("---|---|---|---|---|---|");
  std::printf("\n");
  for (const Family& family : families) {
    const std::string& fam_name = family.name;
    for (const Perturbation& pert : perturbations) {
      std::printf("| %s | %s |", fam_name.c_str(), pert.name.c_str());
      for (const std::string& t : trackers) {
        const Cell& c = cells[fam_name + "|" + pert.name + "|" + t];
        std::printf(" %d/%d (%d) |", c.arrived, c.runs, c.planned);
        if (c.speed.empty()) {
          std::printf(" - | - |");
        } else {
          std::printf(" %.3f | %.1f |", Med(c.speed), 1e3 * Med(c.landing));
        }
        if (c.simulated == 0) {
          std::printf(" - | - | - |");
        } else {
          std::printf(" %.1f %% | %.1f | %.1f |", 100 * Med(c.torque), 1e3 * Med(c.slip), 1e3 * Med(c.drift));
        }
      }
      std::printf("\n");
    }
  }
  std::printf("\nperturbations:\n");
  for (const Perturbation& p : perturbations) std::printf("  %-9s %s\n", p.name.c_str(), p.what.c_str());
  return 0;
}

// spot_pipeline: terrain -> footstep plan -> crawl gait -> WBC (or gait) reference -> Bullet
// simulation, in one process through the libraries.
//   spot_pipeline [--terrain T.json] --out run/ [--tracker wbc|gait] [--step --sprawl-x
//     --sprawl-y --lr-margin --no-lr-margin --heading --time-limit] [--knots --duration --mu]
//     [--com-margin --max-crouch --support-com-margin --swing-height --swing-duration
//     --shift-duration --pre-swing-hold --zmp-excursion]
//     [--kp --kd --rate --[no-]feedforward --[no-]posture] [--sim-mu --command-latency
//     --payload-mass --payload-offset --push --random-push --encoder-noise --gyro-noise ...]
//     [--terrain-error M --terrain-error-seed S] [--urdf F] [--quiet]
// Without --terrain: terrain_io::DefaultTerrain(); --course L|S|U [--course-seed N]: a built-in
// course that turns (terrain_io::GenerateCourseTerrain), whose centreline the plan and gait
// follow. Writes run/plan.json, plan.svg, gait.json, gait.svg, traj.json (wbc), sim.csv, summary.json and, once the simulation ran, terrain.json
// (the stones) and replay.html (spot_view: the run in 3-D with plots). The folder is one unit: the run is written
// into a staging folder beside it (".run.staging-*") and moved into place when it ends; a
// previous run there is kept as run.prev; a second run on the same --out is refused while the
// first runs (lock ".run.lock" beside it); a non-empty --out that is not a run (no
// summary.json) is refused. summary.json is always written once the run started, failures and
// internal errors included; after kill -9 the folder still holds the previous run, whole.
// Exit codes: 0 Spot arrived; 3 a stage failed (no plan, gait cannot be built, a WBC step
// failed, Spot fell or did not arrive; the last line says which); 2 bad input (arguments,
// terrain file, an --out that is locked, not a run or not writable, a full disk: --out is left
// as it was); 1 internal error (summary.json says where).
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <footstep_planner/cli_options.h>
#include <spot_io/file.h>
#include <terrain_io/terrain_error.h>
#include <terrain_io/terrain_file.h>
#include <spot_sim/cli_options.h>
#include <terrain_io/terrain_family.h>
#include <terrain_io/terrain_generator.h>
#include <spot_kinematics/model.h>

#include "spot_pipeline/crawl_cli.h"
#include "spot_pipeline/pipeline.h"

namespace {
constexpr int kArrived = 0, kInternal = 1, kBadInput = 2, kStageFailed = 3;
/// --course's default seed: the built-in L course Spot walks (docs/benchmarks_spot_sim.md).
constexpr unsigned long long kDefaultCourseSeed = 9;
}

int main(int argc, char** argv) {
  using namespace spot_pipeline;
  CLI::App app{"spot_pipeline: plan, gait, whole-body trajectory and simulation of Spot on stepping stones"};
  PipelineOptions o;
  std::string terrain_path, out_dir;
  footstep_planner::PlannerCliOptions planner_cli;
  bool quiet = false;
  auto* terrain_opt =
      app.add_option("--terrain", terrain_path, "terrain JSON (default: the built-in default terrain)");
  std::string course;
  unsigned long long course_seed = kDefaultCourseSeed;
  auto* course_opt =
      app.add_option("--course", course,
                     "a built-in course that turns, instead of --terrain: L (90 deg), S or U (180 deg) "
                     "(terrain_io::GenerateCourseTerrain, narrow stones; the lr margin and the gait "
                     "follow its centreline)")
          ->check(CLI::IsMember({"L", "S", "U"}))
          ->excludes(terrain_opt);
  app.add_option("--course-seed", course_seed, "the stones of --course (default " +
                                                   std::to_string(kDefaultCourseSeed) +
                                                   ": the one Spot is measured to walk)")
      ->check(CLI::NonNegativeNumber)
      ->needs(course_opt);
  app.add_option("--out", out_dir, "output folder (created if missing; a previous run in it is kept as <out>.prev)")->required();
  app.add_option("--tracker", o.tracker, "gait (default: the reference from the gait, no WBC; the better measured arrival) or wbc (spot_wbc trajectory)")
      ->check(CLI::IsMember({"wbc", "gait"}))
      ->capture_default_str();
  footstep_planner::AddPlannerCliOptions(app, o.planner, planner_cli, "planner: ");
  app.add_option("--knots", o.wbc.knots, "wbc: knots per step (>= 4)")->capture_default_str();
  app.add_option("--duration", o.wbc.duration, "wbc: nominal step duration [s]")->capture_default_str();
  app.add_option("--mu", o.wbc.mu, "wbc: PLANNING friction pyramid coefficient (|f_x|, |f_y| <= mu f_z)")
      ->capture_default_str();
  app.add_option("--plan-shrink", o.plan_shrink,
                 "m: plan and gait on the stones shrunk by this, simulate on the stones themselves")
      ->capture_default_str();
  app.add_option("--torque-limit", o.wbc.torque_limit_ratio,
                 "wbc: stance legs' static joint torques within this x effort, in [0, 10] (0: off)")->capture_default_str();
  app.add_flag("--hold-last-forces,!--no-hold-last-forces", o.wbc_hold_last_forces,
               "wbc: knot N-2's forces over each step's last interval (off: the exact WBC integration needs knot N-1's)")->capture_default_str();
  AddCrawlCliOptions(app, o);
  spot_sim::AddTrackerCliOptions(app, o.control);
  spot_sim::SimCliOptions sim_cli;
  spot_sim::AddSimCliOptions(app, o.sim, sim_cli);
  app.add_option("--terrain-error", o.terrain_error,
                 "m: the planner gets every stone moved by a random offset up to this")->capture_default_str();
  app.add_option("--terrain-error-seed", o.terrain_error_seed, "seed of the terrain error")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  int max_stones = spot_sim::kDefaultMaxStones;
  spot_sim::AddMaxStonesCliOption(app, max_stones);
  app.add_option("--urdf", o.urdf_path, "Spot URDF (default: spot_kinematics' installed one)");
  app.add_flag("--quiet", quiet, "only the stage lines and the result");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  {
    const std::string err = footstep_planner::ApplyPlannerCliOptions(planner_cli, &o.planner);
    if (!err.empty()) {
      std::cerr << "spot_pipeline: planner: " << err << "\n";
      return kBadInput;
    }
  }
  {
    // The random push is placed by RunPipeline once the walk's duration is known.
    spot_sim::SimCliOptions no_random = sim_cli;
    no_random.random_push_force = 0.0;
    const std::string err = spot_sim::ApplySimCliOptions(no_random, 0.0, 0.0, &o.sim);
    if (!err.empty()) {
      std::cerr << "spot_pipeline: " << err << "\n";
      return kBadInput;
    }
    o.random_push_force = sim_cli.random_push_force;
    o.random_push_duration = sim_cli.random_push_duration;
    o.random_push_seed = sim_cli.random_push_seed;
  }
  terrain_io::Terrain terrain;
  try {
    CheckPipelineOptions(o);
    if (!course.empty()) {
      terrain_io::CourseOptions co;
      co.shape = *terrain_io::ParseCourseName(course);
      co.seed = course_seed;
      terrain = terrain_io::GenerateCourseTerrain(co);
      o.terrain_source = "<built-in course " + course + ", seed " + std::to_string(course_seed) + ">";
    } else if (terrain_path.empty()) {
      terrain = terrain_io::DefaultTerrain();
    } else {
      terrain = terrain_io::LoadTerrainFile(terrain_path);
      o.terrain_source = terrain_path;
    }
    const std::string count_error = spot_sim::CheckStoneCount(terrain.stones.size(), max_stones,
                                                              o.terrain_source);
    if (!count_error.empty()) throw std::invalid_argument(count_error);
    // A bad URDF is bad input, found before any work (not an internal error in the gait stage).
    if (!o.urdf_path.empty()) (void)spot_kinematics::LoadModel(o.urdf_path);
  } catch (const terrain_io::TerrainError& e) {
    std::cerr << "spot_pipeline: bad terrain: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "spot_pipeline: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "spot_pipeline: " << e.what() << "\n";
    return kBadInput;
  }

  std::cout << "spot_pipeline: terrain " << o.terrain_source << " (" << terrain.stones.size()
            << " stones), tracker " << o.tracker << ", output " << out_dir << "\n"
            << std::flush;
  int stage_no = 0;
  const auto progress = [&](const ProgressEvent& e) {
    switch (e.kind) {
      case ProgressEvent::Kind::kStageStarted:
        ++stage_no;
        break;
      case ProgressEvent::Kind::kStageFinished: {
        const std::string name = e.stage == "trajectory" ? "trajectory [" + o.tracker + "]" : e.stage;
        std::printf("[%d/4] %-18s %-6s %9.0f ms  %s\n", stage_no, name.c_str(),
                    ToString(e.result->status), e.result->ms, e.result->message.c_str());
        std::fflush(stdout);
        break;
      }
      case ProgressEvent::Kind::kDetail:
        if (!quiet) {
          std::printf("      %s: %s\n", e.stage.c_str(), e.text.c_str());
          std::fflush(stdout);
        }
        break;
    }
  };
  try {
    const PipelineResult r = RunPipelineInFolder(terrain, o, out_dir, progress);
    std::printf("spot_pipeline: %.0f ms in all; files in %s%s\n", r.total_ms, out_dir.c_str(),
                r.previous_run.empty() ? "" : (" (the previous run is now " + r.previous_run + ")").c_str());
    if (!r.internal_error.empty()) {
      std::fprintf(stderr, "spot_pipeline: internal error in stage '%s': %s (summary.json says so)\n",
                   r.failed_stage.c_str(), r.internal_error.c_str());
      return kInternal;
    }
    if (r.arrived) {
      std::printf("spot_pipeline: Spot ARRIVED (tracker %s, %d plan steps, %d stances, median "
                  "landing error %.3f m, speed %.3f m/s, real-time factor %.1f wall / %.1f CPU)\n",
                  o.tracker.c_str(), r.plan_steps, r.gait_stances, r.median_landing_error,
                  r.forward_speed, r.real_time_factor, r.real_time_factor_cpu);
      return kArrived;
    }
    // A failed stage is the run's result (exit 3), said on stdout after the stage lines and on
    // stderr, like every failure.
    std::printf("spot_pipeline: Spot did NOT arrive: stage '%s' failed: %s\n",
                r.failed_stage.c_str(), r.failure.c_str());
    std::fflush(stdout);
    std::fprintf(stderr, "spot_pipeline: Spot did NOT arrive: stage '%s' failed: %s\n",
                 r.failed_stage.c_str(), r.failure.c_str());
    return kStageFailed;
  } catch (const PipelineInputError& e) {
    std::cerr << "spot_pipeline: " << e.what() << "\n";
    return kBadInput;
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_pipeline: --out: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "spot_pipeline: internal error: " << e.what() << "\n";
    return kInternal;
  }
}

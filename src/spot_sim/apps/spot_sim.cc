// spot_sim: the simulated Spot (Bullet) walking a gait on the stepping stones, driven by
// spot_control's tracker through the robot interface (sensors in, joint commands out).
//   spot_sim --gait gait.json --terrain T.json --out run/ [--kp 2000 --kd 100 --rate 1000
//            --sim-mu 0.8 --duration-per-step S --no-feedforward --servo-mode implicit|explicit
//            --command-latency S --payload-mass KG --push t,d,fx,fy,fz ...]
// Writes run/sim.csv (state at 100 Hz), run/summary.json, run/terrain.json (the stones) and
// run/replay.html (spot_view: the run in 3-D with plots), all atomically (docs/formats.md).
// Exit codes: 0 arrived (success); 3 fell or failed; 2 bad input; 1 internal error.
// Writes run/sim.csv (state at 100 Hz) and run/summary.json as one unit (docs/formats.md).
// Exit codes: 0 arrived (success); 3 fell or failed; 2 bad input (an option out of its range,
// a bad file, more stones than --max-stones, an unwritable --out or a full disk: nothing
// written); 1 internal error.
//
// Input: the gait (spot_gait's gait.json) is turned into a joint trajectory by
// spot_control::TrajectoryFromGait (IK of the stances, min-jerk body shifts and foot swings).
// spot_wbc's trajectory is tracked by spot_pipeline (JointTrajectoryFromWbc).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spot_control/gait_trajectory.h>
#include <spot_io/file.h>
#include <spot_io/option_range.h>
#include <spot_view/replay.h>
#include <terrain_io/terrain_file.h>

#include "spot_sim/cli_options.h"
#include "spot_sim/runner.h"
#include "spot_sim/sim_io.h"
#include "spot_sim/simulator.h"

int main(int argc, char** argv) {
  using namespace spot_sim;
  CLI::App app{"Simulate Spot walking a gait on stepping stones (Bullet robot, spot_control tracker)"};
  std::string gait_path, terrain_path, out_dir;
  SimOptions so;
  SimCliOptions sim_cli;
  spot_control::TrackerOptions to;
  spot_control::GaitTrajectoryOptions go;
  RunOptions ro;
  double duration_per_step = 0.0;
  int max_stones = kDefaultMaxStones;
  bool quiet = false;
  app.add_option("--gait", gait_path, "gait JSON written by spot_gait")->required();
  app.add_option("--terrain", terrain_path, "terrain JSON (terrain_gen / footstep_plan)")->required();
  app.add_option("--out", out_dir, "output directory (created if missing)")->required();
  app.add_option("--urdf", so.urdf_path, "Spot URDF (default: spot_kinematics' installed one)");
  AddSimCliOptions(app, so, sim_cli);
  app.add_option("--mu", so.contact.friction, "same as --sim-mu (kept for old scripts)");
  AddTrackerCliOptions(app, to);
  app.add_option("--duration-per-step", duration_per_step,
                 "seconds per step: body shift and swing get half each (default: shift >= 0.8 s "
                 "by the ZMP rule, swing 0.6 s)");
  app.add_option("--swing-height", go.swing_height, "foot lift (m)")->capture_default_str();
  app.add_option("--settle", ro.settle_time, "settling time before the gait (s)")->capture_default_str();
  AddMaxStonesCliOption(app, max_stones);
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  const std::string tracker_error = CheckTrackerCliOptions(to);
  if (!tracker_error.empty()) {
    std::cerr << "spot_sim: " << tracker_error << "\n";
    return 2;
  }
  const std::string range_error = spot_io::CheckOptionRanges({
      {"--duration-per-step", duration_per_step, 0, 60, "s"},
      {"--swing-height", go.swing_height, 0, 0.5, "m"},
      {"--settle", ro.settle_time, 0, 60, "s"},
  });
  if (!range_error.empty()) {
    std::cerr << "spot_sim: " << range_error << "\n";
    return 2;
  }
  if (duration_per_step > 0) {
    go.shift_duration = go.swing_duration = duration_per_step / 2.0;
    go.zmp_excursion = 0.0;
  }
  std::unique_ptr<Simulator> sim;
  std::vector<spot_kinematics::Stance> stances;
  terrain_io::Terrain terrain;
  spot_control::GaitTrajectoryStats stats;
  spot_control::JointTrajectory traj;
  try {
    terrain = terrain_io::LoadTerrainFile(terrain_path);
    const std::string count_error = CheckStoneCount(terrain.stones.size(), max_stones, terrain_path);
    if (!count_error.empty()) {
      std::cerr << "spot_sim: " << count_error << "\n";
      return 2;
    }
    const spot_kinematics::Model model = so.urdf_path.empty() ? spot_kinematics::LoadDefaultModel()
                                                              : spot_kinematics::LoadModel(so.urdf_path);
    stances = spot_kinematics::LoadGait(gait_path, &model);
    // The gait must stand on the terrain it is simulated on (issue 15: a gait is validated
    // against its terrain wherever it is read).
    spot_kinematics::CheckGaitOnTerrain(stances, spot_kinematics::FromTerrainIo(terrain),
                                        gait_path, terrain_path);
    traj = spot_control::TrajectoryFromGait(model, stances, go, &stats);
    const std::string sim_error = ApplySimCliOptions(
        sim_cli, ro.settle_time, ro.settle_time + traj.end_time() - traj.start_time(), &so);
    if (!sim_error.empty()) {
      std::cerr << "spot_sim: " << sim_error << "\n";
      return 2;
    }
    sim = std::make_unique<Simulator>(terrain.stones, so);
  } catch (const std::exception& e) {
    std::cerr << "spot_sim: " << e.what() << "\n";
    return 2;
  }
  const std::filesystem::path dir(out_dir);
  try {
    // The outputs, checked before the simulation (exit 2 like every unwritable output).
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    spot_io::CheckOutputs({{"--out", (dir / "sim.csv").string()}, {"--out", (dir / "summary.json").string()}},
                          {{"--gait", gait_path}, {"--terrain", terrain_path}});
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_sim: --out: " << e.what() << "\n";
    return 2;
  }
  try {
    ro.goal_polygon = terrain.goal;
    if (!quiet) {
      std::cout << "spot_sim: " << stances.size() << " stances, " << traj.footholds.size()
                << " footholds, " << traj.end_time() << " s of trajectory\n";
      ro.on_progress = [](double t, double t_end) {
        std::cout << "  t = " << t << " / " << t_end << " s\n" << std::flush;
      };
    }
    const RunResult r = RunTrajectory(*sim, traj, ro, to);
    RunSummaryInput in;
    in.gait_file = gait_path;
    in.terrain_file = terrain_path;
    in.stances = static_cast<int>(stances.size());
    in.reference = "gait";
    in.gait_trajectory = go;
    in.gait_trajectory_stats = stats;
    in.tracker = to;
    // sim.csv, summary.json and the stones the robot walked on (the replay reads them) as one
    // unit: on a full disk none is replaced.
    const std::string csv = LogToCsv(r, sim->model());
    const std::string summary = SummaryToJson(r, so, ro, in, sim->model());
    const std::string terrain_copy = (dir / "terrain.json").string();
    const std::string terrain_text = terrain_io::TerrainToJson(terrain);
    std::vector<spot_io::FileContents> files{{(dir / "sim.csv").string(), csv},
                                             {(dir / "summary.json").string(), summary}};
    if (!spot_io::SameFile(terrain_copy, terrain_path)) files.push_back({terrain_copy, terrain_text});
    spot_io::WriteFilesAtomically(files);
    spot_view::WriteReplay(dir.string());
    std::cout << "spot_sim: " << ToString(r.status);
    if (r.failure_time) std::cout << " at t = " << *r.failure_time << " s: " << r.failure_reason;
    std::cout << "; max landing error " << r.max_landing_error << " m, estimator drift "
              << r.estimator_final_position_error << " m, real-time factor " << r.real_time_factor
              << " (wall), " << r.real_time_factor_cpu << " (CPU) -> " << (dir / "summary.json").string()
              << "\n";
    return r.is_success() ? 0 : 3;
  } catch (const spot_io::IoError& e) {
    std::cerr << "spot_sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "spot_sim: internal error: " << e.what() << "\n";
    return 1;
  }
}

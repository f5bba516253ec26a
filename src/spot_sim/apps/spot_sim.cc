// spot_sim: Spot walking a gait on the stepping stones in Bullet under joint PD control.
//   spot_sim --gait gait.json --terrain T.json --out run/ [--kp 2000 --kd 100 --rate 1000
//            --mu 0.8 --duration-per-step S --no-feedforward --mode implicit|explicit ...]
// Writes run/sim.csv (state at 100 Hz) and run/summary.json, both atomically.
// Exit codes: 0 arrived (success); 3 fell or failed; 2 bad input; 1 internal error.
//
// Input: the gait (spot_gait's gait.json) is turned into a joint trajectory by
// spot_sim::trajectoryFromGait (IK of the stances, min-jerk body shifts and foot swings).
// TODO(spot_wbc): a --traj traj.json input for spot_wbc's trajectory file (per knot t, q, v,
// contact forces, CoM, plus its 1 kHz resampling) maps onto spot_sim::JointTrajectory
// (t, q, v, base, contact_force, in_contact); it is not implemented yet because that file
// format does not exist yet.
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <terrain_io/terrain_file.h>

#include "spot_sim/gait_trajectory.h"
#include "spot_sim/runner.h"
#include "spot_sim/sim_io.h"
#include "spot_sim/simulator.h"

int main(int argc, char** argv) {
  using namespace spot_sim;
  CLI::App app{"Simulate Spot walking a gait on stepping stones (Bullet, joint PD control)"};
  std::string gait_path, terrain_path, out_dir, mode = "implicit";
  SimOptions so;
  so.controller.feedforward = true;
  GaitTrajectoryOptions go;
  RunOptions ro;
  double duration_per_step = 0.0;
  bool quiet = false;
  app.add_option("--gait", gait_path, "gait JSON written by spot_gait")->required();
  app.add_option("--terrain", terrain_path, "terrain JSON (terrain_gen / footstep_plan)")->required();
  app.add_option("--out", out_dir, "output directory (created if missing)")->required();
  app.add_option("--urdf", so.urdf_path, "Spot URDF (default: spot_kinematics' installed one)");
  app.add_option("--kp", so.controller.kp, "joint PD stiffness (N m/rad)")->capture_default_str();
  app.add_option("--kd", so.controller.kd, "joint PD damping (N m s/rad)")->capture_default_str();
  app.add_option("--rate", so.controller.rate, "reference update rate (Hz), the paper's 32")
      ->capture_default_str();
  app.add_option("--mu", so.contact.friction, "foot-stone friction coefficient")->capture_default_str();
  app.add_option("--mode", mode, "PD integration: implicit | explicit")->capture_default_str();
  app.add_flag("--feedforward,!--no-feedforward", so.controller.feedforward,
               "tau_ff = gravity compensation - J^T f of the planned contact forces (default on)");
  app.add_option("--iterations", so.world.solver_iterations, "solver iterations per step")
      ->capture_default_str();
  app.add_option("--duration-per-step", duration_per_step,
                 "seconds per step: body shift and swing get half each (default: shift >= 0.8 s "
                 "by the ZMP rule, swing 0.6 s)");
  app.add_option("--swing-height", go.swing_height, "foot lift (m)")->capture_default_str();
  app.add_option("--settle", ro.settle_time, "settling time before the gait (s)")->capture_default_str();
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (mode == "implicit") {
    so.controller.mode = PdMode::kImplicit;
  } else if (mode == "explicit") {
    so.controller.mode = PdMode::kExplicit;
  } else {
    std::cerr << "spot_sim: --mode must be implicit or explicit, got '" << mode << "'\n";
    return 2;
  }
  if (!(so.controller.kp >= 0) || !(so.controller.kd >= 0) || !(so.controller.rate > 0) ||
      !(so.contact.friction >= 0) || so.world.solver_iterations < 1 || duration_per_step < 0 ||
      !(go.swing_height >= 0) || !(ro.settle_time >= 0)) {
    std::cerr << "spot_sim: gains, mu, durations must be >= 0, rate > 0, iterations >= 1\n";
    return 2;
  }
  if (duration_per_step > 0) {
    go.shift_duration = go.swing_duration = duration_per_step / 2.0;
    go.zmp_excursion = 0.0;
  }
  std::unique_ptr<Simulator> sim;
  std::vector<spot_kinematics::Stance> stances;
  terrain_io::Terrain terrain;
  try {
    terrain = terrain_io::LoadTerrainFile(terrain_path);
    sim = std::make_unique<Simulator>(terrain.stones, so);
    stances = loadGaitFile(gait_path, sim->model());
  } catch (const std::exception& e) {
    std::cerr << "spot_sim: " << e.what() << "\n";
    return 2;
  }
  try {
    std::filesystem::create_directories(out_dir);
    GaitTrajectoryStats stats;
    const JointTrajectory traj = trajectoryFromGait(sim->model(), stances, go, &stats);
    ro.goal_polygon = terrain.goal;
    if (!quiet) {
      std::cout << "spot_sim: " << stances.size() << " stances, " << traj.footholds.size()
                << " footholds, " << traj.endTime() << " s of trajectory\n";
      ro.on_progress = [](double t, double t_end) {
        std::cout << "  t = " << t << " / " << t_end << " s\n" << std::flush;
      };
    }
    const RunResult r = runTrajectory(*sim, traj, ro);
    RunSummaryInput in;
    in.gait_file = gait_path;
    in.terrain_file = terrain_path;
    in.stances = static_cast<int>(stances.size());
    in.gait_trajectory = go;
    in.gait_trajectory_stats = stats;
    const std::filesystem::path dir(out_dir);
    writeFileAtomically((dir / "sim.csv").string(), logToCsv(r, sim->model()));
    writeFileAtomically((dir / "summary.json").string(),
                        summaryToJson(r, so, ro, in, sim->model()));
    std::cout << "spot_sim: " << toString(r.status);
    if (r.failure_time) std::cout << " at t = " << *r.failure_time << " s: " << r.failure_reason;
    std::cout << "; max landing error " << r.max_landing_error << " m, max tracking error "
              << r.max_tracking_error << " rad, real-time factor " << r.real_time_factor
              << " -> " << (dir / "summary.json").string() << "\n";
    return r.is_success() ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "spot_sim: internal error: " << e.what() << "\n";
    return 1;
  }
}

#pragma once
/// @file
/// Header-only (CLI11): the robot's command-line options, shared by the spot_sim and
/// spot_pipeline CLIs so both spell and check them the same way: --sim-mu, servo, sensors and
/// the perturbations. Include only from programs that use CLI11.

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <spot_control/tracker.h>
#include <spot_io/option_range.h>

#include "spot_sim/sim_options.h"

namespace spot_sim {

/// The most stones a CLI simulates unless --max-stones says otherwise (a Bullet body each; 10^5
/// stones took over 60 s to build: issue 15). footstep_plan's default is the same.
inline constexpr int kDefaultMaxStones = 2000;

/// Adds --max-stones (1 ... 10^6).
inline void AddMaxStonesCliOption(CLI::App& app, int& max_stones) {
  app.add_option("--max-stones", max_stones,
                 "refuse terrains with more stones than this (memory and time grow with them)")
      ->capture_default_str();
}

/// "" or the problem: --max-stones out of range, or more stones than it.
inline std::string CheckStoneCount(std::size_t stones, int max_stones, const std::string& file) {
  std::string problem = spot_io::CheckOptionRange({"--max-stones", double(max_stones), 1, 1e6});
  if (!problem.empty()) return problem;
  if (stones > static_cast<std::size_t>(max_stones)) {
    return file + ": " + std::to_string(stones) + " stones, more than --max-stones " +
           std::to_string(max_stones);
  }
  return "";
}

/// The strings and flags the CLI parses before they become SimOptions.
struct SimCliOptions {
  std::string mode = "implicit";
  std::vector<std::string> pushes;  ///< "start,duration,fx,fy,fz" (s, s, N)
  std::string payload_offset = "0,0,0";
  double random_push_force = 0.0;   ///< N, lateral (+-y), at a random time (seeded)
  double random_push_duration = 0.2;
  unsigned long random_push_seed = 0;
  bool box_friction = false;
  bool no_self_collision = false;
};

/// Adds the robot's options to `app`, writing into `sim` and `cli`.
inline void AddSimCliOptions(CLI::App& app, SimOptions& sim, SimCliOptions& cli) {
  app.add_option("--sim-mu", sim.contact.friction, "robot: simulator's foot-stone friction mu")
      ->capture_default_str();
  app.add_flag("--box-friction", cli.box_friction,
               "robot: Bullet's two friction rows (a box, sqrt 2 mu on the diagonals) instead of the cone");
  app.add_flag("--no-self-collision", cli.no_self_collision, "robot: legs pass through each other");
  app.add_option("--servo-mode,--mode", cli.mode, "robot: PD integration implicit | explicit")->capture_default_str();
  app.add_option("--command-latency", sim.servo.command_latency,
                 "robot: s from a command to the servo (communication + actuator)")->capture_default_str();
  app.add_option("--iterations", sim.world.solver_iterations, "robot: Bullet solver iterations per step")
      ->capture_default_str();
  app.add_option("--encoder-noise", sim.sensors.encoder_noise, "robot: rad std of the joint encoders")
      ->capture_default_str();
  app.add_option("--encoder-velocity-noise", sim.sensors.encoder_velocity_noise,
                 "robot: rad/s std of the joint velocities")->capture_default_str();
  app.add_option("--gyro-noise", sim.sensors.gyro_noise, "robot: rad/s std of the gyro")->capture_default_str();
  app.add_option("--gyro-bias", sim.sensors.gyro_bias, "robot: rad/s gyro bias (each axis)")->capture_default_str();
  app.add_option("--accel-noise", sim.sensors.accel_noise, "robot: m/s^2 std of the accelerometer")
      ->capture_default_str();
  app.add_option("--accel-bias", sim.sensors.accel_bias, "robot: m/s^2 accelerometer bias (each axis)")
      ->capture_default_str();
  app.add_option("--sensor-seed", sim.sensors.seed, "robot: sensor noise seed")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  app.add_option("--contact-threshold", sim.sensors.contact_threshold,
                 "robot: N of normal force that closes a foot's contact switch")->capture_default_str();
  app.add_option("--payload-mass", sim.perturbation.payload_mass,
                 "robot: kg of unmodelled payload on the body")->capture_default_str();
  app.add_option("--payload-offset", cli.payload_offset,
                 "robot: x,y,z (m, body frame) of the payload from the body's CoM")->capture_default_str();
  app.add_option("--push", cli.pushes,
                 "robot: start,duration,fx,fy,fz (s of simulator time, settling included; N, world); repeatable");
  app.add_option("--random-push", cli.random_push_force,
                 "robot: N of one lateral push (sign random) at a random time of the run")->capture_default_str();
  app.add_option("--random-push-duration", cli.random_push_duration, "robot: s")->capture_default_str();
  app.add_option("--random-push-seed", cli.random_push_seed, "robot: seed of the random push")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
}

/// The controller's options (spot_control::TrackerOptions) on the command line.
inline void AddTrackerCliOptions(CLI::App& app, spot_control::TrackerOptions& t) {
  app.add_option("--kp", t.kp, "controller: joint stiffness sent to the servo (N m/rad)")->capture_default_str();
  app.add_option("--kd", t.kd, "controller: joint damping sent to the servo (N m s/rad)")->capture_default_str();
  app.add_option("--rate", t.rate, "controller: reference update rate (Hz), the paper's 32")->capture_default_str();
  app.add_flag("--feedforward,!--no-feedforward", t.feedforward,
               "controller: tau_ff = gravity compensation - J^T f of the planned contact forces")
      ->capture_default_str();
  app.add_flag("--posture,!--no-posture", t.posture.enabled,
               "controller: body-posture feedback on the estimated pose")->capture_default_str();
  app.add_flag("--mpc,!--no-mpc", t.mpc,
               "controller: the feed-forward's contact forces from the centroidal MPC on the estimated state")
      ->capture_default_str();
  app.add_option("--mpc-rate", t.mpc_rate, "controller: MPC solves per second (Hz)")->capture_default_str();
}

/// "" or the problem of a TrackerOptions from the command line. Ranges: --kp [0, 1e5] N m/rad,
/// --kd [0, 1e4] N m s/rad, --rate [1, 1e4] Hz, --mpc-rate [1, 1000] Hz.
inline std::string CheckTrackerCliOptions(const spot_control::TrackerOptions& t) {
  return spot_io::CheckOptionRanges({{"--kp", t.kp, 0, 1e5, "N m/rad"},
                                     {"--kd", t.kd, 0, 1e4, "N m s/rad"},
                                     {"--rate", t.rate, 1, 1e4, "Hz"},
                                     {"--mpc-rate", t.mpc_rate, 1, 1000, "Hz"}});
}

/// Comma-separated numbers; false on any bad or missing one.
inline bool ParseNumbers(const std::string& text, std::size_t n, std::vector<double>* out) {
  out->clear();
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(x)) return false;
      out->push_back(x);
    } catch (const std::exception&) {
      return false;
    }
  }
  return out->size() == n;
}

/// "" or the first number of `sim` outside its documented range (docs/formats.md, spot_sim
/// README), named by its option: wide enough for every study, narrow enough that no value
/// reaches Bullet as nonsense. ApplySimCliOptions and spot_pipeline's CheckPipelineOptions.
inline std::string CheckSimOptionRanges(const SimOptions& sim) {
  const SensorOptions& s = sim.sensors;
  return spot_io::CheckOptionRanges({
      {"--sim-mu", sim.contact.friction, 0, 10},
      {"--command-latency", sim.servo.command_latency, 0, 1, "s"},
      {"--iterations", double(sim.world.solver_iterations), 1, 10000},
      {"--encoder-noise", s.encoder_noise, 0, 1, "rad"},
      {"--encoder-velocity-noise", s.encoder_velocity_noise, 0, 100, "rad/s"},
      {"--gyro-noise", s.gyro_noise, 0, 10, "rad/s"},
      {"--gyro-bias", s.gyro_bias, -10, 10, "rad/s"},
      {"--accel-noise", s.accel_noise, 0, 100, "m/s^2"},
      {"--accel-bias", s.accel_bias, -100, 100, "m/s^2"},
      {"--contact-threshold", s.contact_threshold, 0, 1e4, "N"},
      {"--payload-mass", sim.perturbation.payload_mass, 0, 100, "kg"},
  });
}

/// Turns the parsed strings into `sim` (the random push needs the run's time span, sim time:
/// it starts uniformly in [t0, t1 - duration]). Returns an error naming the option, or "".
inline std::string ApplySimCliOptions(const SimCliOptions& cli, double t0, double t1, SimOptions* sim) {
  if (cli.mode == "implicit") {
    sim->servo.mode = PdMode::kImplicit;
  } else if (cli.mode == "explicit") {
    sim->servo.mode = PdMode::kExplicit;
  } else {
    return "--servo-mode must be implicit or explicit, got '" + cli.mode + "'";
  }
  sim->contact.cone_friction = !cli.box_friction;
  sim->contact.self_collision = !cli.no_self_collision;
  std::string problem = CheckSimOptionRanges(*sim);
  if (problem.empty()) {
    problem = spot_io::CheckOptionRanges({
        {"--random-push", cli.random_push_force, -1e4, 1e4, "N"},
        {"--random-push-duration", cli.random_push_duration, 0, 100, "s", true},
    });
  }
  if (!problem.empty()) return problem;
  std::vector<double> v;
  if (!ParseNumbers(cli.payload_offset, 3, &v)) {
    return "--payload-offset must be x,y,z (three numbers), got '" + cli.payload_offset + "'";
  }
  for (double x : v) {
    if (!(std::fabs(x) <= 1.0)) return "--payload-offset: each of x,y,z must be in [-1, 1] m, got '" + cli.payload_offset + "'";
  }
  sim->perturbation.payload_offset_x = v[0];
  sim->perturbation.payload_offset_y = v[1];
  sim->perturbation.payload_offset_z = v[2];
  for (const std::string& p : cli.pushes) {
    if (!ParseNumbers(p, 5, &v) || !(v[0] >= 0 && v[0] <= 1e5) || !(v[1] >= 0 && v[1] <= 100) ||
        !(std::fabs(v[2]) <= 1e4 && std::fabs(v[3]) <= 1e4 && std::fabs(v[4]) <= 1e4)) {
      return "--push must be start,duration,fx,fy,fz with start in [0, 1e5] s, duration in [0, 100] s "
             "and each force in [-1e4, 1e4] N, got '" + p + "'";
    }
    Push push;
    push.start = v[0];
    push.duration = v[1];
    push.force_x = v[2];
    push.force_y = v[3];
    push.force_z = v[4];
    sim->perturbation.pushes.push_back(push);
  }
  if (cli.random_push_force != 0.0) {
    sim->perturbation.pushes.push_back(RandomLateralPush(
        cli.random_push_force, cli.random_push_duration, t0, t1, cli.random_push_seed));
  }
  return "";
}

}  // namespace spot_sim

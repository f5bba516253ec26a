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

#include "spot_sim/sim_options.h"

namespace spot_sim {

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
  app.add_option("--sensor-seed", sim.sensors.seed, "robot: sensor noise seed")->capture_default_str();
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
  app.add_option("--random-push-seed", cli.random_push_seed, "robot: seed of the random push")->capture_default_str();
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
}

/// "" or the problem of a TrackerOptions from the command line.
inline std::string CheckTrackerCliOptions(const spot_control::TrackerOptions& t) {
  if (!(t.kp >= 0) || !std::isfinite(t.kp) || !(t.kd >= 0) || !std::isfinite(t.kd)) {
    return "--kp and --kd must be finite and >= 0";
  }
  if (!(t.rate > 0) || !std::isfinite(t.rate)) return "--rate must be > 0";
  return "";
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
  if (!(sim->contact.friction >= 0) || !std::isfinite(sim->contact.friction)) return "--sim-mu must be >= 0";
  if (!(sim->servo.command_latency >= 0)) return "--command-latency must be >= 0";
  if (sim->world.solver_iterations < 1) return "--iterations must be >= 1";
  const SensorOptions& s = sim->sensors;
  for (double x : {s.encoder_noise, s.encoder_velocity_noise, s.gyro_noise, s.accel_noise, s.contact_threshold}) {
    if (!(x >= 0) || !std::isfinite(x)) return "sensor noises and --contact-threshold must be >= 0";
  }
  if (!std::isfinite(s.gyro_bias) || !std::isfinite(s.accel_bias)) return "sensor biases must be finite";
  if (!(sim->perturbation.payload_mass >= 0) || !std::isfinite(sim->perturbation.payload_mass)) {
    return "--payload-mass must be >= 0";
  }
  std::vector<double> v;
  if (!ParseNumbers(cli.payload_offset, 3, &v)) {
    return "--payload-offset must be x,y,z (three numbers), got '" + cli.payload_offset + "'";
  }
  sim->perturbation.payload_offset_x = v[0];
  sim->perturbation.payload_offset_y = v[1];
  sim->perturbation.payload_offset_z = v[2];
  for (const std::string& p : cli.pushes) {
    if (!ParseNumbers(p, 5, &v) || v[1] < 0) {
      return "--push must be start,duration,fx,fy,fz with duration >= 0, got '" + p + "'";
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
    if (!std::isfinite(cli.random_push_force) || !(cli.random_push_duration > 0)) {
      return "--random-push needs a finite force and --random-push-duration > 0";
    }
    sim->perturbation.pushes.push_back(RandomLateralPush(
        cli.random_push_force, cli.random_push_duration, t0, t1, cli.random_push_seed));
  }
  return "";
}

}  // namespace spot_sim

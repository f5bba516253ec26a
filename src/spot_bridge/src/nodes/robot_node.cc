// spot_robot_node: spot_sim's simulated Spot as a ROS 2 robot. Its joint servo and physics run
// at 1 kHz (--time-step 0.001; spot_sim's implicit PD is the servo, one constraint row per joint
// in every physics step); it exchanges sensors and commands with the controller at
// --control-rate (500 Hz: every second servo step, Spot's joint-level API streams commands to a
// faster servo loop in the same way; the servo holds the newest command in between). Every
// control tick it publishes /joint_states (sensor_msgs/JointState: encoders, velocities, servo
// torques), /imu (sensor_msgs/Imu: gyro and accelerometer averaged over the servo steps of the
// tick, no orientation), /foot_contacts
// (spot_gcs_msgs/FootContacts), the simulator's true pose /odom (nav_msgs/Odometry, world ->
// body: for viewers and the recorder; the controller never reads it) and /clock
// (rosgraph_msgs/Clock); it executes /joint_command (spot_gcs_msgs/JointCommand) in its joint
// servo. Every command is checked (joint names, 12 entries per field, finite, gains >= 0);
// a bad one is rejected, counted and never reaches the servo.
//
// Time: --lockstep (default): the robot steps only when the command answering its latest sample
// has arrived (deterministic on a loaded machine; --lockstep-timeout s of wall clock without it
// ends the run, exit 4). --realtime: the robot steps at wall-clock pace and applies the newest
// command; when no valid command came for more than --watchdog s of robot time, it holds a
// damped stand (the last commanded positions, zero velocity and feed-forward, --watchdog-kp /
// --watchdog-kd) until commands return, as a real robot does. Its clock starts once a
// controller has matched its topics (at most --controller-wait s).
//
// It is also the run's referee: it places the robot at the reference's (/reference) first knot
// and computes spot_sim's ground-truth metrics (arrived / fell, landing errors, ...) against
// it, writing DIR/sim.csv and DIR/sim_summary.json (spot_sim's summary) with --out DIR.
//   spot_robot_node [--out DIR] [--lockstep|--realtime] [--time-step 0.001] [--control-rate 500]
//                   [--domain N] [--transport shm|udp]
// Exit 0 arrived, 3 did not arrive (fell / failed), 4 an input or the controller timed out,
// 2 bad option, 1 internal error.
#include <algorithm>
#include <deque>
#include <filesystem>
#include <thread>

#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <rosgraph_msgs/msg/ClockPubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <spot_gcs_msgs/msg/FootContactsPubSubTypes.h>
#include <spot_gcs_msgs/msg/JointCommandPubSubTypes.h>
#include <spot_gcs_msgs/msg/ReferenceTrajectoryPubSubTypes.h>
#include <spot_gcs_msgs/msg/RunRecordPubSubTypes.h>
#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <spot_io/file.h>
#include <spot_sim/runner.h>
#include <spot_sim/sim_io.h>
#include <spot_sim/simulator.h>

#include "convert.h"
#include "node_common.h"

using namespace spot_bridge;

namespace {
struct Timeout : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_robot_node: the simulated Spot as a ROS 2 robot (and the run's referee)"};
  NodeCommon c;
  std::string out_dir;
  bool realtime = false, lockstep = false;
  double lockstep_timeout = 10.0, watchdog = 0.05, watchdog_kp = 300.0, watchdog_kd = 30.0;
  double odom_rate = 100.0;
  double time_step = 1e-3;  // the 1 kHz servo (spot_sim's default step is 2 ms)
  double control_rate = 500.0;
  double controller_wait = 10.0;
  AddCommonOptions(app, c);
  app.add_option("--out", out_dir, "write sim.csv and sim_summary.json into this folder");
  auto* ls = app.add_flag("--lockstep", lockstep, "step only when the command for the latest sample arrived (default)");
  app.add_flag("--realtime", realtime, "step at wall-clock pace, publish /clock")->excludes(ls);
  app.add_option("--lockstep-timeout", lockstep_timeout, "s of wall clock to wait for a command, [0.01, 600]")
      ->check(FiniteRange(0.01, 600.0))->capture_default_str();
  app.add_option("--watchdog", watchdog, "s of robot time without a valid command before the damped stand, [0.002, 10]")
      ->check(FiniteRange(0.002, 10.0))->capture_default_str();
  app.add_option("--watchdog-kp", watchdog_kp, "N m/rad of the damped stand, [0, 5000]")
      ->check(FiniteRange(0.0, 5000.0))->capture_default_str();
  app.add_option("--watchdog-kd", watchdog_kd, "N m s/rad of the damped stand, [0, 500]")
      ->check(FiniteRange(0.0, 500.0))->capture_default_str();
  app.add_option("--time-step", time_step, "s, the physics and servo step (1 kHz; spot_sim's default is 0.002), [1e-4, 0.01]")
      ->check(FiniteRange(1e-4, 0.01))->capture_default_str();
  app.add_option("--control-rate", control_rate,
                 "Hz of the sensor samples and commands: a whole number of servo steps per tick, [10, 1/time-step]")
      ->check(FiniteRange(10.0, 1e4))->capture_default_str();
  app.add_option("--controller-wait", controller_wait, "s, realtime: wait this long for a controller before the clock starts, [0, 600]")
      ->check(FiniteRange(0.0, 600.0))->capture_default_str();
  app.add_option("--odom-rate", odom_rate, "Hz of /odom, [1, 1000]")->check(FiniteRange(1.0, 1000.0))->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  // Whole servo steps per control tick: 1 / (control_rate * time_step) must be an integer >= 1.
  const double steps_per_tick_f = 1.0 / (control_rate * time_step);
  const long steps_per_tick = std::lround(steps_per_tick_f);
  if (steps_per_tick < 1 || std::abs(steps_per_tick_f - static_cast<double>(steps_per_tick)) > 1e-6) {
    std::fprintf(stderr, "spot_robot_node: --control-rate %g Hz is not a whole number of %g s servo steps per tick "
                 "(1 / (rate * step) = %g)\n", control_rate, time_step, steps_per_tick_f);
    return 2;
  }
  InstallStopHandlers();
  NodeReport report("robot", c.report);
  try {
    Participant p(MakeParticipantOptions(c, "robot"));
    Reader<spot_gcs_msgs::msg::SteppingStonesPubSubType> terrain_in(p, "/terrain", Qos::kLatched);
    Reader<spot_gcs_msgs::msg::ReferenceTrajectoryPubSubType> ref_in(p, "/reference", Qos::kLatched);
    Reader<spot_gcs_msgs::msg::JointCommandPubSubType> cmd_in(p, "/joint_command", Qos::kStream);
    Reader<nav_msgs::msg::OdometryPubSubType> est_in(p, "/controller/odometry", Qos::kStream);
    Writer<sensor_msgs::msg::JointStatePubSubType> js_out(p, "/joint_states", Qos::kStream);
    Writer<sensor_msgs::msg::ImuPubSubType> imu_out(p, "/imu", Qos::kStream);
    Writer<spot_gcs_msgs::msg::FootContactsPubSubType> fc_out(p, "/foot_contacts", Qos::kStream);
    Writer<nav_msgs::msg::OdometryPubSubType> odom_out(p, "/odom", Qos::kStream);
    Writer<rosgraph_msgs::msg::ClockPubSubType> clock_out(p, "/clock", Qos::kStream);
    Writer<spot_gcs_msgs::msg::RunRecordPubSubType> record_out(p, "/sim/run_record", Qos::kLatched);
    long rejected = 0, accepted = 0, watchdog_trips = 0, watchdog_steps = 0;
    std::string last_rejection;
    // Round trip: sample published -> the command answering it received (wall clock).
    std::deque<std::pair<long long, std::chrono::steady_clock::time_point>> published;
    std::vector<double> round_trip_us;
    long missed = 0;  // realtime: samples whose command had not come when the next step was due
    double lockstep_wait_s = 0.0;
    auto finish = [&](int code, const std::string& msg) {
      for (auto s : {terrain_in.stats(), ref_in.stats(), cmd_in.stats(), est_in.stats(), js_out.stats(),
                     imu_out.stats(), fc_out.stats(), odom_out.stats(), clock_out.stats(), record_out.stats()}) {
        report.add(s);
      }
      report.extra()["mode"] = realtime ? "realtime" : "lockstep";
      report.extra()["commands_accepted"] = accepted;
      report.extra()["commands_rejected"] = rejected;
      report.extra()["last_rejection"] = last_rejection.empty() ? nlohmann::json(nullptr) : nlohmann::json(last_rejection);
      report.extra()["watchdog_trips"] = watchdog_trips;
      report.extra()["watchdog_steps"] = watchdog_steps;
      report.extra()["lockstep_wait_s"] = lockstep_wait_s;
      report.extra()["time_step"] = time_step;
      report.extra()["servo_rate_hz"] = 1.0 / time_step;
      report.extra()["control_rate_hz"] = control_rate;
      report.extra()["servo_steps_per_command"] = steps_per_tick;
      report.extra()["commands_missed"] = missed;
      if (!round_trip_us.empty()) {
        std::vector<double> r = round_trip_us;
        std::sort(r.begin(), r.end());
        auto q = [&](double f) { return r[std::min(r.size() - 1, static_cast<std::size_t>(f * static_cast<double>(r.size())))]; };
        report.extra()["round_trip_us"] = {{"samples", r.size()}, {"p50", q(0.5)}, {"p90", q(0.9)},
                                           {"p99", q(0.99)}, {"max", r.back()}};
      }
      return report.finish(code, msg);
    };
    spot_gcs_msgs::msg::SteppingStones tm;
    spot_gcs_msgs::msg::ReferenceTrajectory rm;
    if (!WaitFor(terrain_in, tm, c.wait_timeout)) return finish(g_stop ? 0 : 4, g_stop ? "" : "no /terrain within the wait timeout");
    if (!WaitFor(ref_in, rm, c.wait_timeout)) return finish(g_stop ? 0 : 4, g_stop ? "" : "no /reference within the wait timeout");
    const terrain_io::Terrain terrain = FromMsg(tm);
    const spot_control::JointTrajectory traj = FromMsg(rm);
    spot_sim::SimOptions so;  // spot_pipeline's robot: spot_sim's defaults
    so.world.time_step = time_step;
    spot_sim::Simulator sim(terrain.stones, so);
    const spot_kinematics::Model& model = sim.model();
    spot_sim::RunOptions ro;
    ro.goal_polygon = terrain.goal;
    ro.on_progress = [](double t, double t_end) { std::fprintf(stderr, "robot: t = %.1f / %.1f s\n", t, t_end); };
    ro.progress_interval = 5.0;
    const double dt = so.world.time_step;

    SensorMsgs sm;
    spot_gcs_msgs::msg::JointCommand cm;
    nav_msgs::msg::Odometry em;
    rosgraph_msgs::msg::Clock clk;
    std::optional<double> last_published, last_step;
    spot_control::ImuReading imu_sum;  // the IMU readings of the servo steps since the last sample
    imu_sum.linear_acceleration.setZero();
    imu_sum.angular_velocity.setZero();
    long imu_steps = 0;
    spot_control::JointCommand current;  // what the servo executes
    bool have_command = false, in_watchdog = false;
    double last_valid_time = 0.0;
    std::optional<spot_control::BaseEstimate> estimate;
    const double control_period = dt * static_cast<double>(steps_per_tick);
    long odom_every = std::max(1L, std::lround(1.0 / (odom_rate * control_period))), tick = 0;
    auto wall0 = std::chrono::steady_clock::now();
    bool clock_started = false;

    auto note_round_trip = [&](long long stamp) {
      while (!published.empty() && published.front().first < stamp) published.pop_front();
      if (!published.empty() && published.front().first == stamp) {
        round_trip_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() -
                                                                          published.front().second).count());
        published.pop_front();
      }
    };
    auto accept = [&](const spot_gcs_msgs::msg::JointCommand& m) -> bool {
      std::string why;
      const auto cmd = FromMsg(m, model, &why);
      if (!cmd) {
        ++rejected;
        if (rejected <= 5 || rejected % 1000 == 0) std::fprintf(stderr, "robot: command rejected (%ld): %s\n", rejected, why.c_str());
        last_rejection = why;
        return false;
      }
      ++accepted;
      current = *cmd;
      have_command = true;
      return true;
    };
    auto take_estimate = [&](long long want_ns) {
      // The controller's estimate for the sample (lockstep: waits up to 0.2 s for it; it is
      // written just before the command, on another topic) or the newest (realtime).
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(want_ns < 0 ? 0 : 200);
      while (est_in.take(em, want_ns < 0 ? std::chrono::microseconds(0)
                                         : std::chrono::duration_cast<std::chrono::microseconds>(
                                               std::max(std::chrono::steady_clock::duration::zero(),
                                                        until - std::chrono::steady_clock::now())))) {
        if (want_ns < 0 || Nanoseconds(em.header().stamp()) == want_ns) {
          const auto& o = em.pose().pose();
          spot_control::BaseEstimate e;
          e.pose.translation() = Eigen::Vector3d(o.position().x(), o.position().y(), o.position().z());
          e.pose.linear() = Eigen::Quaterniond(o.orientation().w(), o.orientation().x(), o.orientation().y(),
                                               o.orientation().z()).normalized().toRotationMatrix();
          const auto& tw = em.twist().twist();
          e.linear_velocity = e.pose.linear() * Eigen::Vector3d(tw.linear().x(), tw.linear().y(), tw.linear().z());
          e.angular_velocity = e.pose.linear() * Eigen::Vector3d(tw.angular().x(), tw.angular().y(), tw.angular().z());
          estimate = e;
          if (want_ns >= 0) return;
        }
      }
    };

    const spot_sim::Controller remote = [&](const spot_control::SensorData& s, double, bool,
                                            spot_sim::ControllerOutput& out) {
      if (g_stop.load()) throw Stopped("stopped");
      // A new servo step (RunTrajectory calls this every servo step, and twice with the same
      // sample where the trajectory starts); a control tick is a new step at a multiple of the
      // control period: the sample is published and (lockstep) its command awaited.
      const bool new_step = !last_step || s.time != *last_step;
      const bool fresh = new_step && std::lround(s.time / dt) % steps_per_tick == 0;
      last_step = s.time;
      if (new_step) {
        imu_sum.linear_acceleration += s.imu.linear_acceleration;
        imu_sum.angular_velocity += s.imu.angular_velocity;
        ++imu_steps;
      }
      if (new_step && realtime) {
        if (!clock_started) {
          // The clock starts when a controller is there: a writer on /joint_command and a reader
          // of /joint_states matched (up to --controller-wait s; then it starts anyway and the
          // watchdog holds the stand).
          const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(controller_wait);
          while ((cmd_in.matched() < 1 || js_out.matched() < 1) && std::chrono::steady_clock::now() < until && !g_stop) {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
          }
          wall0 = std::chrono::steady_clock::now() - std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                         std::chrono::duration<double>(s.time));
          clock_started = true;
        }
        // Wall-clock pacing of every servo step: robot time t is due at wall0 + t. Until then,
        // take the commands that answer earlier samples (their round trip is timed when they
        // arrive); one that arrives between two control ticks is applied from the next servo
        // step.
        const auto due = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(s.time));
        for (auto now = std::chrono::steady_clock::now(); now < due; now = std::chrono::steady_clock::now()) {
          if (cmd_in.take(cm, std::chrono::duration_cast<std::chrono::microseconds>(due - now)) && accept(cm)) {
            last_valid_time = FromTime(cm.header().stamp());
            note_round_trip(Nanoseconds(cm.header().stamp()));
          }
        }
      }
      if (fresh) {
        // The sample's IMU is the mean over the servo steps since the last sample (spot_sim
        // reads it per step: the acceleration is that step's velocity change), as an IMU that
        // integrates over its output period reports it: a controller sampling every second
        // step would otherwise see only half of the velocity changes (measured: its estimate
        // drifted 2.2 cm over the default run instead of 0.5 cm).
        spot_control::SensorData sample = s;
        sample.imu.linear_acceleration = imu_sum.linear_acceleration / static_cast<double>(imu_steps);
        sample.imu.angular_velocity = imu_sum.angular_velocity / static_cast<double>(imu_steps);
        imu_sum.linear_acceleration.setZero();
        imu_sum.angular_velocity.setZero();
        imu_steps = 0;
        ToMsgs(sample, model, sm);
        js_out.write(sm.joints);
        imu_out.write(sm.imu);
        fc_out.write(sm.contacts);
        clk.clock(ToTime(s.time));
        clock_out.write(clk);
        if (tick++ % odom_every == 0) {
          const spot_sim::RobotState& gt = sim.ground_truth();
          nav_msgs::msg::Odometry o = ToOdometry(s.time, gt.base, gt.base_linear_velocity,
                                                 gt.base_angular_velocity, "world", "body");
          odom_out.write(o);
        }
        last_published = s.time;
        const long long want = Nanoseconds(sm.joints.header().stamp());
        if (realtime && !published.empty()) {  // the previous sample's command did not come in time
          ++missed;
          published.clear();
        }
        published.emplace_back(want, std::chrono::steady_clock::now());
        if (!realtime) {
          const auto t0 = std::chrono::steady_clock::now();
          const auto deadline = t0 + std::chrono::duration<double>(lockstep_timeout);
          bool got = false;
          while (!got) {
            if (g_stop.load()) throw Stopped("stopped");
            if (std::chrono::steady_clock::now() > deadline) {
              throw Timeout("no command for the sample at t = " + std::to_string(s.time) + " s within " +
                            std::to_string(lockstep_timeout) + " s (lockstep)");
            }
            if (!cmd_in.take(cm, std::chrono::milliseconds(20))) continue;
            if (Nanoseconds(cm.header().stamp()) != want) continue;  // an old answer
            got = accept(cm);
            if (got) note_round_trip(want);
          }
          take_estimate(want);
          lockstep_wait_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          last_valid_time = s.time;
        } else {
          while (cmd_in.take(cm)) {  // late answers (already counted as missed)
            if (accept(cm)) last_valid_time = FromTime(cm.header().stamp());
          }
          take_estimate(-1);
        }
      }
      if (realtime && (!have_command || s.time - last_valid_time > watchdog)) {
        if (!in_watchdog) {
          ++watchdog_trips;
          in_watchdog = true;
          std::fprintf(stderr, "robot: no valid command for %.3f s at t = %.3f s: damped stand\n",
                       s.time - last_valid_time, s.time);
          if (!have_command) current.q = s.q;  // never commanded: hold where it stands
          current.v.setZero();
          current.tau_ff.setZero();
          current.kp.setConstant(watchdog_kp);
          current.kd.setConstant(watchdog_kd);
        }
        ++watchdog_steps;
      } else {
        in_watchdog = false;
      }
      out.command = current;
      out.estimate = estimate;
    };
    spot_sim::RunResult run;
    try {
      run = spot_sim::RunTrajectory(sim, traj, ro, remote);
    } catch (const Timeout& e) {
      return finish(4, e.what());
    } catch (const Stopped&) {
      return finish(1, "stopped before the run ended");
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    report.extra()["sim"] = {{"status", spot_sim::ToString(run.status)}, {"arrived", run.is_success()},
                             {"sim_time", run.sim_time}, {"wall_time", wall},
                             {"footholds", run.footholds.size()}, {"max_landing_error", run.max_landing_error}};
    spot_sim::RunSummaryInput in;
    in.gait_file = (std::filesystem::path(out_dir) / "gait.json").string();
    in.terrain_file = "/terrain";
    in.reference = "gait";
    const std::string summary = spot_sim::SummaryToJson(run, so, ro, in, model) + "\n";
    const std::string csv = spot_sim::LogToCsv(run, model);
    if (!out_dir.empty()) {
      std::filesystem::create_directories(out_dir);
      spot_io::WriteFilesAtomically({{(std::filesystem::path(out_dir) / "sim.csv").string(), csv},
                                     {(std::filesystem::path(out_dir) / "sim_summary.json").string(), summary}});
    }
    // The referee's record (the log and the summary, latched) for the recorder: run.mcap then
    // holds everything the run's replay needs (spot_mcap_replay). Waits until the readers have
    // it, so the recorder stopped after this node ends still writes it.
    spot_gcs_msgs::msg::RunRecord record = ToRunRecord(csv, summary, run.sim_time);
    record_out.write(record);
    if (record_out.matched() > 0 && !record_out.WaitAcknowledged(std::chrono::seconds(10))) {
      std::fprintf(stderr, "robot: /sim/run_record (%u log rows) not acknowledged by every reader within 10 s\n", record.rows());
    }
    std::fprintf(stderr, "robot: %s after %.1f s simulated (%.1f s wall), max landing error %.4f m%s\n",
                 spot_sim::ToString(run.status), run.sim_time, wall, run.max_landing_error,
                 run.failure_reason.empty() ? "" : (": " + run.failure_reason).c_str());
    return finish(run.is_success() ? 0 : 3, run.is_success() ? "" : "Spot did not arrive: " + run.failure_reason);
  } catch (const std::exception& e) {
    return report.finish(1, e.what());
  }
}

// spot_controller_node: the controller as a ROS 2 node. /reference + the robot's sensors
// (/joint_states, /imu, /foot_contacts, one sample = the three messages with the same stamp) ->
// /joint_command (spot_gcs_msgs/JointCommand, stamped with the sample it answers) and its base
// estimate /controller/odometry (nav_msgs/Odometry, same stamp). It runs spot_control's
// TrajectoryTracker on the sensors only (no ground truth), once per sample: at the robot's
// control rate (500 Hz by default, 1 kHz in pipeline_1khz) in either time mode (the robot
// paces it).
//   spot_controller_node [--start-time 0.5] [--lead 0.002] [--domain N] [--transport ..]
// Reference clock: the robot stands (the reference's first knot held) while the sample time is
// before --start-time (the robot's settling time); after it, the reference time is
// start + (t - start_time) + lead: the command made from the sample at t is applied by the
// servo over [t, t + T] (T the robot's control period), so it aims at the reference at t + T
// (as spot_sim's runner does; lead = T: the default 2 ms is the robot's 500 Hz control period
// and spot_sim's 2 ms step). The estimator starts at the reference's first base pose lifted
// by --start-clearance (where the robot is placed).
// Exit 0 when stopped, 4 no reference within --wait-timeout, 2 bad option, 1 internal error.
#include <optional>

#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <spot_control/tracker.h>
#include <spot_gcs_msgs/msg/FootContactsPubSubTypes.h>
#include <spot_gcs_msgs/msg/JointCommandPubSubTypes.h>
#include <spot_gcs_msgs/msg/ReferenceTrajectoryPubSubTypes.h>
#include <spot_sim/runner.h>
#include <spot_sim/sim_options.h>

#include "convert.h"
#include "node_common.h"

using namespace spot_bridge;

int main(int argc, char** argv) {
  CLI::App app{"spot_controller_node: /reference + sensors -> /joint_command"};
  NodeCommon c;
  const spot_sim::RunOptions run_defaults;
  double start_time = run_defaults.settle_time, lead = 1.0 / 500.0, start_clearance = run_defaults.start_clearance;
  AddCommonOptions(app, c);
  app.add_option("--start-time", start_time, "s of robot time when the reference starts, [0, 60]")
      ->check(FiniteRange(0.0, 60.0))->capture_default_str();
  app.add_option("--lead", lead, "s the reference time leads the sample time, [0, 0.1]")
      ->check(FiniteRange(0.0, 0.1))->capture_default_str();
  app.add_option("--start-clearance", start_clearance, "m the robot is lifted at placement, [0, 0.1]")
      ->check(FiniteRange(0.0, 0.1))->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  InstallStopHandlers();
  NodeReport report("controller", c.report);
  try {
    const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
    const spot_control::TrackerOptions tracker_options;  // spot_pipeline's controller
    Participant p(MakeParticipantOptions(c, "controller"));
    Reader<spot_gcs_msgs::msg::ReferenceTrajectoryPubSubType> ref_in(p, "/reference", Qos::kLatched);
    Reader<sensor_msgs::msg::JointStatePubSubType> js_in(p, "/joint_states", Qos::kStream);
    Reader<sensor_msgs::msg::ImuPubSubType> imu_in(p, "/imu", Qos::kStream);
    Reader<spot_gcs_msgs::msg::FootContactsPubSubType> fc_in(p, "/foot_contacts", Qos::kStream);
    Writer<spot_gcs_msgs::msg::JointCommandPubSubType> cmd_out(p, "/joint_command", Qos::kStream);
    Writer<nav_msgs::msg::OdometryPubSubType> est_out(p, "/controller/odometry", Qos::kStream);
    long samples = 0, bad_samples = 0;
    auto finish = [&](int code, const std::string& msg) {
      for (auto s : {ref_in.stats(), js_in.stats(), imu_in.stats(), fc_in.stats(), cmd_out.stats(), est_out.stats()}) {
        report.add(s);
      }
      report.extra()["samples"] = samples;
      report.extra()["bad_samples"] = bad_samples;
      return report.finish(code, msg);
    };
    spot_gcs_msgs::msg::ReferenceTrajectory rm;
    if (!WaitFor(ref_in, rm, c.wait_timeout)) {
      return g_stop ? finish(0, "") : finish(4, "no /reference within the wait timeout");
    }
    auto traj = std::make_unique<spot_control::JointTrajectory>(FromMsg(rm));
    auto tracker = std::make_unique<spot_control::TrajectoryTracker>(model, *traj, tracker_options);
    bool started = false;
    sensor_msgs::msg::JointState js;
    sensor_msgs::msg::Imu imu;
    spot_gcs_msgs::msg::FootContacts fc;
    long long imu_t = -1, fc_t = -1;
    spot_gcs_msgs::msg::JointCommand cm;
    const auto t_wall0 = std::chrono::steady_clock::now();
    std::optional<double> first_sample_wall, first_sample_t, last_sample_t;
    while (!g_stop.load()) {
      if (ref_in.take(rm)) {  // a new reference (re-plan): start over on it
        traj = std::make_unique<spot_control::JointTrajectory>(FromMsg(rm));
        tracker = std::make_unique<spot_control::TrajectoryTracker>(model, *traj, tracker_options);
        started = false;
      }
      if (!js_in.take(js, std::chrono::milliseconds(50))) continue;
      const long long t = Nanoseconds(js.header().stamp());
      // The IMU and contact messages of the same sample (reliable and in order per topic).
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (imu_t < t && std::chrono::steady_clock::now() < deadline && !g_stop) {
        if (imu_in.take(imu, std::chrono::milliseconds(20))) imu_t = Nanoseconds(imu.header().stamp());
      }
      while (fc_t < t && std::chrono::steady_clock::now() < deadline && !g_stop) {
        if (fc_in.take(fc, std::chrono::milliseconds(20))) fc_t = Nanoseconds(fc.header().stamp());
      }
      if (imu_t != t || fc_t != t) {
        ++bad_samples;
        continue;
      }
      spot_control::SensorData s;
      try {
        s = FromMsgs(js, imu, fc, model);
      } catch (const std::invalid_argument& e) {
        ++bad_samples;
        std::fprintf(stderr, "controller: sample rejected: %s\n", e.what());
        continue;
      }
      if (!started) {
        Eigen::Isometry3d start = traj->base.empty() ? Eigen::Isometry3d::Identity() : traj->base.front();
        start.translation().z() += start_clearance;
        tracker->reset(start, s);
        started = true;
      }
      const bool hold = s.time < start_time - 1e-9;
      const double t_ref = traj->start_time() + std::max(0.0, s.time - start_time + lead);
      const spot_control::JointCommand& cmd = tracker->update(s, t_ref, hold);
      const spot_control::BaseEstimate& est = tracker->estimate();
      nav_msgs::msg::Odometry odom = ToOdometry(s.time, est.pose, est.linear_velocity,
                                                est.angular_velocity, "world", "body");
      est_out.write(odom);  // before the command: the robot in lockstep waits for the command
      ToMsg(cmd, s.time, model, cm);
      cm.header().stamp(js.header().stamp());
      cmd_out.write(cm);
      ++samples;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall0).count();
      if (!first_sample_wall) {
        first_sample_wall = wall;
        first_sample_t = s.time;
      }
      last_sample_t = s.time;
      report.extra()["rate_hz"] = wall > *first_sample_wall ? (samples - 1) / (wall - *first_sample_wall) : 0.0;
    }
    return finish(0, "");
  } catch (const std::exception& e) {
    return report.finish(1, e.what());
  }
}

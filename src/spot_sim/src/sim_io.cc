#include "spot_sim/sim_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <spot_io/file.h>
#include <spot_io/json.h>

namespace spot_sim {
namespace {

using json = nlohmann::json;
using spot_kinematics::BodyPose;
using spot_kinematics::Vector12d;

std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(9) << v;
  return s.str();
}

json VecJson(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json OptJson(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json FiniteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

std::string LogToCsv(const RunResult& r, const spot_kinematics::Model& model) {
  std::ostringstream o;
  auto rpy = [](const Eigen::Matrix3d& R) {
    return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)),
                           std::atan2(R(1, 0), R(0, 0)));
  };
  o << "t,x,y,z,qw,qx,qy,qz,roll,pitch,yaw";
  for (const auto& n : model.joint_names) o << "," << n;
  for (auto leg : spot_kinematics::kAllLegs) o << ",contact_" << spot_kinematics::LegName(leg);
  o << ",vx,vy,vz,est_x,est_y,est_z,est_roll,est_pitch,est_yaw,est_vx,est_vy,est_vz";
  for (const auto& n : model.joint_names) o << ",cmd_" << n;
  for (const auto& n : model.joint_names) o << ",tau_" << n;
  for (auto leg : spot_kinematics::kAllLegs) {
    const std::string l(spot_kinematics::LegName(leg));
    o << ",foot_" << l << "_x,foot_" << l << "_y,foot_" << l << "_z";
  }
  for (auto leg : spot_kinematics::kAllLegs) {
    const std::string l(spot_kinematics::LegName(leg));
    o << ",force_" << l << "_x,force_" << l << "_y,force_" << l << "_z";
  }
  for (auto leg : spot_kinematics::kAllLegs) o << ",switch_" << spot_kinematics::LegName(leg);
  o << ",ref_x,ref_y,ref_z,ref_qw,ref_qx,ref_qy,ref_qz";
  for (const auto& n : model.joint_names) o << ",ref_" << n;
  o << ",com_x,com_y,com_z";
  o << "\n";
  for (const LogRow& row : r.log) {
    const Eigen::Quaterniond q(row.base.linear());
    const Eigen::Vector3d a = rpy(row.base.linear());
    const Eigen::Vector3d p = row.base.translation();
    o << num(row.t) << "," << num(p.x()) << "," << num(p.y()) << "," << num(p.z()) << ","
      << num(q.w()) << "," << num(q.x()) << "," << num(q.y()) << "," << num(q.z()) << ","
      << num(a.x()) << "," << num(a.y()) << "," << num(a.z());
    for (int i = 0; i < 12; ++i) o << "," << num(row.q(i));
    for (bool c : row.contact) o << "," << (c ? 1 : 0);
    for (int i = 0; i < 3; ++i) o << "," << num(row.base_velocity(i));
    const Eigen::Vector3d pe = row.base_estimate.translation();
    const Eigen::Vector3d ae = rpy(row.base_estimate.linear());
    for (int i = 0; i < 3; ++i) o << "," << num(pe(i));
    for (int i = 0; i < 3; ++i) o << "," << num(ae(i));
    for (int i = 0; i < 3; ++i) o << "," << num(row.base_velocity_estimate(i));
    for (int i = 0; i < 12; ++i) o << "," << num(row.q_cmd(i));
    for (int i = 0; i < 12; ++i) o << "," << num(row.tau(i));
    for (const auto& f : row.feet) o << "," << num(f.x()) << "," << num(f.y()) << "," << num(f.z());
    for (const auto& f : row.foot_force) o << "," << num(f.x()) << "," << num(f.y()) << "," << num(f.z());
    for (bool c : row.contact_switch) o << "," << (c ? 1 : 0);
    if (row.base_ref) {
      const Eigen::Quaterniond qr(row.base_ref->linear());
      const Eigen::Vector3d pr = row.base_ref->translation();
      o << "," << num(pr.x()) << "," << num(pr.y()) << "," << num(pr.z()) << "," << num(qr.w()) << ","
        << num(qr.x()) << "," << num(qr.y()) << "," << num(qr.z());
    } else {
      o << ",nan,nan,nan,nan,nan,nan,nan";  // the trajectory has no base pose
    }
    for (int i = 0; i < 12; ++i) o << "," << num(row.q_ref(i));
    o << "," << num(row.com.x()) << "," << num(row.com.y()) << "," << num(row.com.z());
    o << "\n";
  }
  return o.str();
}

std::string SummaryToJson(const RunResult& r, const SimOptions& sim, const RunOptions& run,
                          const RunSummaryInput& in, const spot_kinematics::Model& model) {
  json j;
  j["status"] = ToString(r.status);
  j["success"] = r.is_success();
  j["fall_time"] = OptJson(r.fall_time);
  j["failure_time"] = OptJson(r.failure_time);
  j["failure_reason"] = r.failure_reason.empty() ? json(nullptr) : json(r.failure_reason);
  j["final_stance_reached"] = r.final_stance_reached;
  j["goal_reached"] = r.goal_reached;
  json ff = json::object();
  for (auto leg : spot_kinematics::kAllLegs) {
    ff[std::string(spot_kinematics::LegName(leg))] =
        VecJson(r.final_feet[static_cast<std::size_t>(spot_kinematics::LegIndex(leg))]);
  }
  j["final_feet"] = ff;
  json fh = json::array();
  for (const FootholdResult& f : r.footholds) {
    fh.push_back({{"leg", std::string(spot_kinematics::LegName(f.leg))},
                  {"stance", f.stance_index},
                  {"planned_time", f.planned_time},
                  {"measured_time", f.measured_time},
                  {"touchdown_time", OptJson(f.touchdown_time)},
                  {"planned", VecJson(f.planned)},
                  {"actual", VecJson(f.actual)},
                  {"error", f.error},
                  {"error_xy", f.error_xy},
                  {"in_contact", f.in_contact},
                  {"planned_stone", f.planned_stone},
                  {"stone", f.stone}});
  }
  j["footholds"] = fh;
  j["max_landing_error"] = r.max_landing_error;
  j["max_tracking_error"] = r.max_tracking_error;
  j["max_tracking_joint"] =
      r.max_tracking_joint >= 0 ? json(model.joint_names[static_cast<std::size_t>(r.max_tracking_joint)])
                                : json(nullptr);
  j["max_tracking_error_per_joint"] = std::vector<double>(
      r.max_tracking_error_per_joint.data(), r.max_tracking_error_per_joint.data() + 12);
  j["max_roll_pitch"] = r.max_roll_pitch;
  j["max_height_error"] = r.max_height_error;
  j["max_torque_ratio"] = r.max_torque_ratio;
  j["sim_time"] = r.sim_time;
  j["wall_time"] = r.wall_time;
  j["torque_limit_fraction"] = r.torque_limit_fraction;
  j["torque_limit_ratio"] = run.torque_limit_ratio;
  j["max_friction_ratio"] = r.max_friction_ratio;
  j["edge_contact_time"] = r.edge_contact_time;
  j["friction_mu_sim"] = sim.contact.friction;
  j["slip"] = {{"stances", r.stance_slips.size()}, {"median", r.median_slip}, {"max", r.max_slip},
               {"per_stance", r.stance_slips}};
  j["time_two_or_fewer_feet"] = r.time_two_or_fewer_feet;
  j["forward_speed"] = r.forward_speed;
  j["self_collision_time"] = OptJson(r.self_collision_time);
  j["self_collision_links"] = r.self_collision_links.empty() ? json(nullptr) : json(r.self_collision_links);
  j["estimator_error"] = {{"max_position", r.estimator_max_position_error},
                          {"rms_position", r.estimator_rms_position_error},
                          {"final_position", r.estimator_final_position_error},
                          {"max_orientation", r.estimator_max_orientation_error},
                          {"max_velocity", r.estimator_max_velocity_error},
                          {"rms_velocity", r.estimator_rms_velocity_error}};
  // A controller in another process may not report its estimate (runner.h, Controller).
  if (!r.estimator_measured) j["estimator_error"] = nullptr;
  j["cpu_time"] = r.cpu_time;
  j["real_time_factor"] = r.real_time_factor;  // kept: = real_time_factor_wall
  j["real_time_factor_wall"] = r.real_time_factor;
  j["real_time_factor_cpu"] = r.real_time_factor_cpu;
  j["steps"] = r.steps;
  j["mpc"] = in.tracker.mpc ? json{{"solves", r.mpc_solves}, {"inaccurate", r.mpc_inaccurate},
                                   {"failures", r.mpc_failures},
                                   {"solve_time_median", r.mpc_solve_time_median},
                                   {"solve_time_p99", r.mpc_solve_time_p99},
                                   {"solve_time_max", r.mpc_solve_time_max}}
                            : json(nullptr);
  j["inputs"] = {{"gait", in.gait_file}, {"terrain", in.terrain_file}, {"stances", in.stances}};
  const auto& w = sim.world;
  const auto& c = sim.contact;
  const auto& sv = sim.servo;
  const auto& se = sim.sensors;
  const auto& pe = sim.perturbation;
  const auto& k = in.tracker;
  json pushes = json::array();
  for (const Push& p : pe.pushes) {
    pushes.push_back({{"start", p.start}, {"duration", p.duration},
                      {"force", {p.force_x, p.force_y, p.force_z}}});
  }
  j["options"] = {
      {"world", {{"gravity", w.gravity}, {"time_step", w.time_step}, {"pit_floor_z", w.pit_floor_z},
                 {"solver_iterations", w.solver_iterations}, {"contact_erp", w.contact_erp},
                 {"friction_erp", w.friction_erp}, {"joint_limit_erp", w.joint_limit_erp},
                 {"linear_slop", w.linear_slop}, {"warmstarting", w.warmstarting},
                 {"residual_threshold", w.residual_threshold}}},
      {"contact", {{"friction", c.friction}, {"restitution", c.restitution},
                   {"cone_friction", c.cone_friction}, {"stone_margin", c.stone_margin},
                   {"contact_distance", c.contact_distance}, {"foot_tolerance", c.foot_tolerance},
                   {"self_collision", c.self_collision}}},
      {"servo", {{"mode", ToString(sv.mode)}, {"joint_damping", sv.joint_damping},
                 {"command_latency", sv.command_latency}}},
      {"sensors", {{"seed", se.seed}, {"encoder_noise", se.encoder_noise},
                   {"encoder_velocity_noise", se.encoder_velocity_noise},
                   {"gyro_noise", se.gyro_noise}, {"gyro_bias", se.gyro_bias},
                   {"accel_noise", se.accel_noise}, {"accel_bias", se.accel_bias},
                   {"contact_threshold", se.contact_threshold}}},
      {"perturbation", {{"payload_mass", pe.payload_mass},
                        {"payload_offset", {pe.payload_offset_x, pe.payload_offset_y, pe.payload_offset_z}},
                        {"pushes", pushes}}},
      {"controller", {{"kp", k.kp}, {"kd", k.kd}, {"rate", k.rate}, {"feedforward", k.feedforward},
                      {"posture", k.posture.enabled}, {"posture_gain", k.posture.gain},
                      {"posture_blend_time", k.posture.blend_time},
                      {"estimator_uses_schedule", k.estimator_uses_schedule},
                      {"estimator_tilt_correction_time", k.estimator.tilt_correction_time},
                      {"mpc", k.mpc}, {"mpc_rate", k.mpc_rate},
                      {"mpc_horizon", k.mpc_options.horizon}, {"mpc_dt", k.mpc_options.dt},
                      {"mpc_mu", k.mpc_options.mu}}},
      {"run", {{"settle_time", run.settle_time}, {"log_rate", run.log_rate},
               {"max_roll_pitch", run.max_roll_pitch}, {"max_height_error", run.max_height_error},
               {"min_body_height", run.min_body_height}, {"landing_delay", run.landing_delay},
               {"final_foot_tolerance", run.final_foot_tolerance},
               {"post_failure_time", run.post_failure_time}}},
      {"reference", in.reference},
      {"trajectory", in.reference != "gait" ? json(nullptr) : json{{"initial_hold", in.gait_trajectory.initial_hold},
                      {"shift_duration", in.gait_trajectory.shift_duration},
                      {"swing_duration", in.gait_trajectory.swing_duration},
                      {"swing_height", in.gait_trajectory.swing_height},
                      {"final_shift_duration", in.gait_trajectory.final_shift_duration},
                      {"final_hold", in.gait_trajectory.final_hold},
                      {"knot_dt", in.gait_trajectory.knot_dt},
                      {"knots", in.gait_trajectory_stats.knots},
                      {"ik_fallbacks", in.gait_trajectory_stats.ik_fallbacks},
                      {"ik_clamped", in.gait_trajectory_stats.ik_clamped},
                      {"swing_terrain_clearance", in.gait_trajectory.swing_terrain_clearance},
                      {"raised_swings", in.gait_trajectory_stats.raised_swings},
                      {"max_swing_lift", in.gait_trajectory_stats.max_swing_lift},
                      // +infinity (no terrain given) is written as null
                      {"min_swing_clearance", FiniteOrNull(in.gait_trajectory_stats.min_swing_clearance)},
                      {"min_stance_leg_clearance",
                       FiniteOrNull(in.gait_trajectory_stats.min_stance_leg_clearance)}}}};
  return j.dump(2) + "\n";
}


}  // namespace spot_sim

#include "spot_sim/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>
#include <spot_io/cpu_time.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include <ctime>

namespace spot_sim {

const char* ToString(RunStatus s) {
  switch (s) {
    case RunStatus::kArrived: return "arrived";
    case RunStatus::kFell: return "fell";
    case RunStatus::kFailed: return "failed";
  }
  return "failed";
}

namespace {

bool InsidePolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  // Convex polygon of either orientation.
  double sign = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const double c = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    if (c == 0.0) continue;
    if (sign == 0.0) sign = c;
    if (c * sign < 0.0) return false;
  }
  return true;
}

int StoneAt(const std::vector<terrain_io::Stone>& stones, const Eigen::Vector3d& p) {
  int best = -1;
  double best_dz = 0.02;  // the point must be on the stone's top surface (within 2 cm)
  for (std::size_t i = 0; i < stones.size(); ++i) {
    if (!stones[i].Contains(p.head<2>(), 1e-6)) continue;
    const double dz = std::abs(stones[i].z() - p.z());
    if (dz <= best_dz) {
      best_dz = dz;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

RunResult RunTrajectory(Simulator& sim, const JointTrajectory& traj, const RunOptions& o,
                        const spot_control::TrackerOptions& tracker_options) {
  traj.validate();
  // The controller: it gets the sensors and the plan, never sim.ground_truth(). It is made here
  // (not in the loop below) only to reset it at the start placement, which the loop sets.
  std::optional<spot_control::TrajectoryTracker> tracker;
  bool started = false;
  const Controller local = [&](const spot_control::SensorData& s, double t_ref, bool hold,
                               ControllerOutput& out) {
    if (!started) {
      Eigen::Isometry3d start = o.start_base ? *o.start_base : traj.base.front();
      start.translation().z() += o.start_clearance;
      tracker.emplace(sim.model(), traj, tracker_options);
      tracker->reset(start, s);
      started = true;
    }
    out.command = tracker->update(s, t_ref, hold);
    out.estimate = tracker->estimate();
  };
  return RunTrajectory(sim, traj, o, local);
}

RunResult RunTrajectory(Simulator& sim, const JointTrajectory& traj, const RunOptions& o,
                        const Controller& controller) {
  traj.validate();
  if (!controller) throw std::invalid_argument("RunTrajectory: no controller");
  Eigen::Isometry3d start;
  if (o.start_base) {
    start = *o.start_base;
  } else if (!traj.base.empty()) {
    start = traj.base.front();
  } else {
    throw std::invalid_argument("RunTrajectory: the trajectory has no base pose; set start_base");
  }
  start.translation().z() += o.start_clearance;
  const SimOptions& so = sim.options();
  const double dt = so.world.time_step;
  const spot_kinematics::Model& model = sim.model();
  double lowest_stone = std::numeric_limits<double>::infinity();
  for (const auto& s : sim.stones()) lowest_stone = std::min(lowest_stone, s.z());
  if (sim.stones().empty()) lowest_stone = so.world.pit_floor_z;

  RunResult res;
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = spot_io::ThreadCpuSeconds();
  sim.reset(start, traj.q.front());
  ControllerOutput ctl;
  auto control = [&](double t_ref, bool hold) {
    ctl.estimate.reset();
    controller(sim.sensors(), t_ref, hold, ctl);
    if (!ctl.estimate) res.estimator_measured = false;
    sim.SetCommand(ctl.command);
  };
  spot_kinematics::Data data(model);
  const double torque_limit_ratio = o.torque_limit_ratio;
  long torque_limit_steps = 0, metric_steps = 0;
  double est_pos_sq = 0.0, est_vel_sq = 0.0;
  long est_samples = 0;
  auto estimator_metrics = [&]() {
    if (!ctl.estimate) return;
    const RobotState& gt = sim.ground_truth();
    const spot_control::BaseEstimate& e = *ctl.estimate;
    const double ep = (e.pose.translation() - gt.base.translation()).norm();
    const double ev = (e.linear_velocity - gt.base_linear_velocity).norm();
    const double eo = Eigen::AngleAxisd(e.pose.linear() * gt.base.linear().transpose()).angle();
    res.estimator_max_position_error = std::max(res.estimator_max_position_error, ep);
    res.estimator_max_velocity_error = std::max(res.estimator_max_velocity_error, ev);
    res.estimator_max_orientation_error = std::max(res.estimator_max_orientation_error, eo);
    res.estimator_final_position_error = ep;
    est_pos_sq += ep * ep;
    est_vel_sq += ev * ev;
    ++est_samples;
  };
  const long settle_steps = std::lround(o.settle_time / dt);
  for (long i = 0; i < settle_steps; ++i) {
    control(traj.start_time(), /*hold=*/true);
    sim.step();
    estimator_metrics();
  }
  const double t_offset = sim.ground_truth().time - traj.start_time();  // t_ref = sim time - offset
  const double x_start = sim.ground_truth().base.translation().x();
  const long run_steps = std::lround((traj.end_time() - traj.start_time()) / dt);
  // Slip of each stance: the integral of the contact point's material velocity (horizontal).
  std::array<Eigen::Vector2d, kNumLegs> slip_acc{};
  std::array<bool, kNumLegs> in_stance{};
  std::array<Eigen::Vector3d, kNumLegs> prev_foot{};
  for (int l = 0; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    slip_acc[L].setZero();
    in_stance[L] = sim.ground_truth().foot_contact[L];
    prev_foot[L] = sim.ground_truth().foot_position[L];
  }
  auto close_stance = [&](std::size_t L) {
    res.stance_slips.push_back(slip_acc[L].norm());
    slip_acc[L].setZero();
  };
  const long log_every = std::max(1L, std::lround(1.0 / (o.log_rate * dt)));
  const long progress_every = std::max(1L, std::lround(o.progress_interval / dt));

  std::size_t next_foothold = 0;
  std::optional<long> stop_at;
  auto fail = [&](RunStatus status, double t, const std::string& why) {
    if (res.failure_time) return;
    res.failure_time = t;
    res.failure_reason = why;
    res.status = status;
    if (status == RunStatus::kFell) res.fall_time = t;
    if (o.stop_on_failure) stop_at = std::lround(o.post_failure_time / dt);
  };
  std::array<std::optional<double>, kNumLegs> lifted_at{};  // last time each foot left contact
  std::array<bool, kNumLegs> was_in_contact{true, true, true, true};
  std::array<std::optional<double>, kNumLegs> touchdown{};
  long k = 0;
  for (; k <= run_steps; ++k) {
    const double t_ref = traj.start_time() + k * dt;
    control(t_ref, /*hold=*/false);
    if (k > 0) sim.step();
    const RobotState& st = sim.ground_truth();
    const double t_now = st.time - t_offset;
    estimator_metrics();
    if (k > 0) {
      ++metric_steps;
      bool at_limit = false;
      for (int j = 0; j < kNumJoints; ++j) {
        at_limit = at_limit || std::abs(st.tau(j)) >= torque_limit_ratio * model.effort_limit(j);
      }
      if (at_limit) ++torque_limit_steps;
      int down = 0;
      spot_kinematics::ForwardKinematics(model, data, st.base, st.q);  // axis_world
      for (int l = 0; l < kNumLegs; ++l) {
        const auto L = static_cast<std::size_t>(l);
        down += st.foot_contact[L] ? 1 : 0;
        const Eigen::Vector3d& f = st.foot_force[L];
        if (st.foot_contact[L] && f.norm() > o.friction_ratio_min_normal) {
          res.max_friction_ratio = std::max(res.max_friction_ratio, st.foot_friction_ratio[L]);
        }
        // Off the top: a foot pushed more sideways than mu allows on a horizontal top is on a
        // stone's edge or side (its contact normal is tilted).
        if (st.foot_contact[L] && f.z() > o.friction_ratio_min_normal &&
            f.head<2>().norm() > so.contact.friction * f.z() * 1.05) {
          res.edge_contact_time += dt;
        }
        // Lower leg's angular velocity: base + the leg's three joint rates about their axes.
        Eigen::Vector3d w_ll = st.base_angular_velocity;
        const auto& bodies = model.leg(spot_kinematics::kAllLegs[L]).bodies;
        for (int b = 0; b < 3; ++b) {
          const int body = bodies[static_cast<std::size_t>(b)];
          w_ll += data.axis_world[static_cast<std::size_t>(body)] *
                  st.v(model.bodies[static_cast<std::size_t>(body)].q_index);
        }
        const Eigen::Vector3d v_centre = (st.foot_position[L] - prev_foot[L]) / dt;
        const Eigen::Vector3d v_material = v_centre - w_ll.cross(Eigen::Vector3d(0, 0, model.foot_radius));
        prev_foot[L] = st.foot_position[L];
        if (st.foot_contact[L]) {
          slip_acc[L] += v_material.head<2>() * dt;
          in_stance[L] = true;
        } else if (in_stance[L]) {
          in_stance[L] = false;
          close_stance(L);
        }
      }
      if (down <= 2) res.time_two_or_fewer_feet += dt;
      if (st.self_collision && !res.self_collision_time) {
        res.self_collision_time = t_now;
        res.self_collision_links = st.self_collision_links;
      }
    }
    // Tracking error against the continuous reference.
    const TrajectorySample ref = traj.sample(t_now);
    const Vector12d err = (ref.q - st.q).cwiseAbs();
    res.max_tracking_error_per_joint = res.max_tracking_error_per_joint.cwiseMax(err);
    for (int j = 0; j < kNumJoints; ++j) {
      res.max_torque_ratio = std::max(res.max_torque_ratio, std::abs(st.tau(j)) / model.effort_limit(j));
    }
    // Contacts and touchdowns.
    for (int l = 0; l < kNumLegs; ++l) {
      const auto L = static_cast<std::size_t>(l);
      if (was_in_contact[L] && !st.foot_contact[L]) lifted_at[L] = t_now;
      if (!was_in_contact[L] && st.foot_contact[L] && lifted_at[L]) touchdown[L] = t_now;
      was_in_contact[L] = st.foot_contact[L];
    }
    // Failure conditions.
    const Eigen::Matrix3d R = st.base.linear();
    const double roll = std::atan2(R(2, 1), R(2, 2)), pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
    res.max_roll_pitch = std::max({res.max_roll_pitch, std::abs(roll), std::abs(pitch)});
    const double z = st.base.translation().z();
    if (ref.base) {
      res.max_height_error = std::max(res.max_height_error, std::abs(z - ref.base->translation().z()));
    }
    if (!res.failure_time) {
      for (const ForbiddenContact& c : sim.forbidden_contacts()) {
        if (c.stone < 0) {
          fail(RunStatus::kFell, t_now, c.link + " on the pit floor");
        } else {
          fail(RunStatus::kFell, t_now, c.link + " touched stone '" + sim.stones()[static_cast<std::size_t>(c.stone)].name() + "' at (" +
               std::to_string(c.point.x()) + ", " + std::to_string(c.point.y()) + ", " + std::to_string(c.point.z()) + ")");
        }
        break;
      }
    }
    if (!res.failure_time) {
      if (std::abs(roll) > o.max_roll_pitch || std::abs(pitch) > o.max_roll_pitch) {
        fail(RunStatus::kFell, t_now, "roll/pitch " + std::to_string(roll) + "/" +
                                          std::to_string(pitch) + " rad beyond " +
                                          std::to_string(o.max_roll_pitch));
      } else if (ref.base && std::abs(z - ref.base->translation().z()) > o.max_height_error) {
        fail(RunStatus::kFell, t_now, "body height " + std::to_string(z) + " m, planned " +
                                          std::to_string(ref.base->translation().z()));
      } else if (z < lowest_stone + o.min_body_height) {
        fail(RunStatus::kFell, t_now, "body height " + std::to_string(z) + " m below " +
                                          std::to_string(lowest_stone + o.min_body_height));
      }
    }
    // Landing measurements.
    while (next_foothold < traj.footholds.size() &&
           t_now + 1e-9 >= traj.footholds[next_foothold].touchdown_time + o.landing_delay) {
      const PlannedFoothold& pf = traj.footholds[next_foothold];
      const auto L = static_cast<std::size_t>(spot_kinematics::LegIndex(pf.leg));
      FootholdResult fr;
      fr.leg = pf.leg;
      fr.stance_index = pf.stance_index;
      fr.planned_time = pf.touchdown_time;
      fr.measured_time = t_now;
      fr.touchdown_time = touchdown[L];
      fr.planned = pf.contact;
      fr.actual = st.foot_position[L] - Eigen::Vector3d(0, 0, model.foot_radius);
      fr.error = (fr.actual - fr.planned).norm();
      fr.error_xy = (fr.actual - fr.planned).head<2>().norm();
      fr.planned_stone = StoneAt(sim.stones(), pf.contact);
      fr.stone = st.foot_stone[L];
      fr.in_contact = st.foot_contact[L];
      res.max_landing_error = std::max(res.max_landing_error, fr.error);
      res.footholds.push_back(fr);
      touchdown[L].reset();
      ++next_foothold;
    }
    if (k % log_every == 0) {
      LogRow row;
      row.t = t_now;
      row.base = st.base;
      row.base_velocity = st.base_linear_velocity;
      if (ctl.estimate) {
        row.base_estimate = ctl.estimate->pose;
        row.base_velocity_estimate = ctl.estimate->linear_velocity;
      }
      row.q = st.q;
      row.q_cmd = ctl.command.q;
      row.contact_switch = sim.sensors().foot_contact;
      row.tau = st.tau;
      row.foot_force = st.foot_force;
      row.contact = st.foot_contact;
      for (int l = 0; l < kNumLegs; ++l) {
        const auto L = static_cast<std::size_t>(l);
        row.feet[L] = st.foot_position[L] - Eigen::Vector3d(0, 0, model.foot_radius);
      }
      row.base_ref = ref.base;
      row.q_ref = ref.q;
      row.com = spot_kinematics::CenterOfMass(model, data, st.base, st.q);
      res.log.push_back(row);
    }
    if (o.on_progress && k % progress_every == 0) o.on_progress(t_now, traj.end_time());
    if (stop_at && (*stop_at)-- <= 0) break;
  }
  const RobotState& st = sim.ground_truth();
  for (int l = 0; l < kNumLegs; ++l) {
    if (in_stance[static_cast<std::size_t>(l)]) close_stance(static_cast<std::size_t>(l));
  }
  if (!res.stance_slips.empty()) {
    std::vector<double> sl = res.stance_slips;
    std::sort(sl.begin(), sl.end());
    const std::size_t n = sl.size();
    res.median_slip = n % 2 ? sl[n / 2] : 0.5 * (sl[n / 2 - 1] + sl[n / 2]);
    res.max_slip = sl.back();
  }
  res.torque_limit_fraction =
      metric_steps > 0 ? static_cast<double>(torque_limit_steps) / static_cast<double>(metric_steps) : 0.0;
  if (est_samples > 0) {
    res.estimator_rms_position_error = std::sqrt(est_pos_sq / static_cast<double>(est_samples));
    res.estimator_rms_velocity_error = std::sqrt(est_vel_sq / static_cast<double>(est_samples));
  }
  {
    const double t_run = st.time - t_offset - traj.start_time();
    res.forward_speed = t_run > 0 ? (st.base.translation().x() - x_start) / t_run : 0.0;
  }
  // Final stance.
  std::string final_detail;
  bool reached = traj.final_feet.has_value();
  for (int l = 0; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    res.final_feet[L] = st.foot_position[L] - Eigen::Vector3d(0, 0, model.foot_radius);
    if (traj.final_feet) {
      const Eigen::Vector3d& want = (*traj.final_feet)[L];
      const int stone = StoneAt(sim.stones(), want);
      const double d = (res.final_feet[L] - want).norm();
      if (d > o.final_foot_tolerance || !st.foot_contact[L] || st.foot_stone[L] != stone) {
        if (reached) {
          final_detail = std::string(spot_kinematics::LegName(spot_kinematics::kAllLegs[L])) +
                         " is " + std::to_string(d) + " m from its final foothold, " +
                         (st.foot_contact[L] ? "on stone " + std::to_string(st.foot_stone[L])
                                             : std::string("not in contact")) +
                         ", planned stone " + std::to_string(stone);
        }
        reached = false;
      }
    }
  }
  res.final_stance_reached = reached && !res.failure_time;
  res.goal_reached = true;
  if (!o.goal_polygon.empty()) {
    for (int l = 0; l < 2; ++l) {
      if (!InsidePolygon(res.final_feet[static_cast<std::size_t>(l)].head<2>(), o.goal_polygon)) {
        res.goal_reached = false;
      }
    }
  }
  if (!res.failure_time) {
    if (!res.final_stance_reached) {
      fail(RunStatus::kFailed, st.time - t_offset,
           traj.final_feet ? "final stance not reached (a foot is off its planned foothold by more than " +
                                 std::to_string(o.final_foot_tolerance) + " m or not on its stone): " +
                                 final_detail
                           : "the trajectory has no final stance");
    } else if (!res.goal_reached) {
      fail(RunStatus::kFailed, st.time - t_offset, "front feet not in the goal region");
    } else {
      res.status = RunStatus::kArrived;
    }
  }
  res.max_tracking_error = res.max_tracking_error_per_joint.maxCoeff(&res.max_tracking_joint);
  res.steps = settle_steps + k;
  res.sim_time = st.time;
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.cpu_time = spot_io::ThreadCpuSeconds() - cpu0;
  res.real_time_factor = res.wall_time > 0 ? res.sim_time / res.wall_time : 0.0;
  res.real_time_factor_cpu = res.cpu_time > 0 ? res.sim_time / res.cpu_time : 0.0;
  return res;
}

}  // namespace spot_sim

#include "spot_sim/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>
#include <spot_io/cpu_time.h>
#include <spot_io/stats.h>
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

/// What RunTrajectory measures while the robot runs: from ground truth, for the metrics and the
/// run's outcome only (the controller never sees it). One Observe() per control step.
class RunMonitor {
 public:
  RunMonitor(const Simulator& sim, const JointTrajectory& traj, const RunOptions& o, RunResult& res)
      : sim_(sim), traj_(traj), o_(o), res_(res), model_(sim.model()), data_(model_),
        dt_(sim.options().world.time_step) {
    lowest_stone_ = std::numeric_limits<double>::infinity();
    for (const auto& s : sim.stones()) lowest_stone_ = std::min(lowest_stone_, s.z());
    if (sim.stones().empty()) lowest_stone_ = sim.options().world.pit_floor_z;
  }

  /// The estimate against the true base (settling included).
  void MeasureEstimator(const std::optional<spot_control::BaseEstimate>& estimate) {
    if (!estimate) return;
    const RobotState& gt = sim_.ground_truth();
    const spot_control::BaseEstimate& e = *estimate;
    const double ep = (e.pose.translation() - gt.base.translation()).norm();
    const double ev = (e.linear_velocity - gt.base_linear_velocity).norm();
    const double eo = Eigen::AngleAxisd(e.pose.linear() * gt.base.linear().transpose()).angle();
    res_.estimator_max_position_error = std::max(res_.estimator_max_position_error, ep);
    res_.estimator_max_velocity_error = std::max(res_.estimator_max_velocity_error, ev);
    res_.estimator_max_orientation_error = std::max(res_.estimator_max_orientation_error, eo);
    res_.estimator_final_position_error = ep;
    est_pos_sq_ += ep * ep;
    est_vel_sq_ += ev * ev;
    ++est_samples_;
  }

  /// After settling: the time offset of the reference (t_ref = sim time - offset), where the
  /// run starts, and each foot's stance.
  void BeginRun() {
    const RobotState& gt = sim_.ground_truth();
    t_offset_ = gt.time - traj_.start_time();
    x_start_ = gt.base.translation().x();
    for (std::size_t L = 0; L < static_cast<std::size_t>(kNumLegs); ++L) {
      slip_acc_[L].setZero();
      in_stance_[L] = gt.foot_contact[L];
      prev_foot_[L] = gt.foot_position[L];
    }
  }

  double t_offset() const { return t_offset_; }

  /// One control step's state (stepped: the physics has advanced since the last one).
  void Observe(bool stepped, const ControllerOutput& ctl) {
    const RobotState& st = sim_.ground_truth();
    const double t_now = st.time - t_offset_;
    if (stepped) MeasureStep(st, t_now);
    const TrajectorySample ref = traj_.sample(t_now);
    // Tracking error against the continuous reference.
    const Vector12d err = (ref.q - st.q).cwiseAbs();
    res_.max_tracking_error_per_joint = res_.max_tracking_error_per_joint.cwiseMax(err);
    for (int j = 0; j < kNumJoints; ++j) {
      res_.max_torque_ratio = std::max(res_.max_torque_ratio, std::abs(st.tau(j)) / model_.effort_limit(j));
    }
    // Contacts and touchdowns.
    for (std::size_t L = 0; L < static_cast<std::size_t>(kNumLegs); ++L) {
      if (was_in_contact_[L] && !st.foot_contact[L]) lifted_at_[L] = t_now;
      if (!was_in_contact_[L] && st.foot_contact[L] && lifted_at_[L]) touchdown_[L] = t_now;
      was_in_contact_[L] = st.foot_contact[L];
    }
    CheckFailure(st, ref, t_now);
    MeasureLandings(st, t_now);
    if (k_ % log_every() == 0) res_.log.push_back(LogRowOf(st, ref, ctl, t_now));
    ++k_;
  }

  /// True when the run should end now (post_failure_time after a failure, if stop_on_failure).
  bool ShouldStop() { return stop_at_ && (*stop_at_)-- <= 0; }

  /// The first failure of the run (later ones are not recorded).
  void Fail(RunStatus status, double t, const std::string& why) {
    if (res_.failure_time) return;
    res_.failure_time = t;
    res_.failure_reason = why;
    res_.status = status;
    if (status == RunStatus::kFell) res_.fall_time = t;
    if (o_.stop_on_failure) stop_at_ = std::lround(o_.post_failure_time / dt_);
  }

  /// The run's statistics and outcome once the loop ended.
  void Finish() {
    const RobotState& st = sim_.ground_truth();
    for (std::size_t L = 0; L < static_cast<std::size_t>(kNumLegs); ++L) {
      if (in_stance_[L]) CloseStance(L);
    }
    if (!res_.stance_slips.empty()) {
      std::vector<double> sl = res_.stance_slips;
      std::sort(sl.begin(), sl.end());
      const std::size_t n = sl.size();
      res_.median_slip = n % 2 ? sl[n / 2] : 0.5 * (sl[n / 2 - 1] + sl[n / 2]);
      res_.max_slip = sl.back();
    }
    res_.torque_limit_fraction =
        metric_steps_ > 0 ? static_cast<double>(torque_limit_steps_) / static_cast<double>(metric_steps_) : 0.0;
    if (est_samples_ > 0) {
      res_.estimator_rms_position_error = std::sqrt(est_pos_sq_ / static_cast<double>(est_samples_));
      res_.estimator_rms_velocity_error = std::sqrt(est_vel_sq_ / static_cast<double>(est_samples_));
    }
    const double t_run = st.time - t_offset_ - traj_.start_time();
    res_.forward_speed = t_run > 0 ? (st.base.translation().x() - x_start_) / t_run : 0.0;
    std::string final_detail;
    res_.final_stance_reached = FinalStanceReached(st, &final_detail) && !res_.failure_time;
    res_.goal_reached = true;
    if (!o_.goal_polygon.empty()) {
      for (std::size_t L = 0; L < 2; ++L) {
        if (!InsidePolygon(res_.final_feet[L].head<2>(), o_.goal_polygon)) res_.goal_reached = false;
      }
    }
    if (!res_.failure_time) {
      if (!res_.final_stance_reached) {
        Fail(RunStatus::kFailed, st.time - t_offset_,
             traj_.final_feet ? "final stance not reached (a foot is off its planned foothold by more than " +
                                    std::to_string(o_.final_foot_tolerance) + " m or not on its stone): " +
                                    final_detail
                              : "the trajectory has no final stance");
      } else if (!res_.goal_reached) {
        Fail(RunStatus::kFailed, st.time - t_offset_, "front feet not in the goal region");
      } else {
        res_.status = RunStatus::kArrived;
      }
    }
    res_.max_tracking_error = res_.max_tracking_error_per_joint.maxCoeff(&res_.max_tracking_joint);
  }

 private:
  long log_every() const { return std::max(1L, std::lround(1.0 / (o_.log_rate * dt_))); }

  void CloseStance(std::size_t L) {
    res_.stance_slips.push_back(slip_acc_[L].norm());
    slip_acc_[L].setZero();
  }

  /// Per physics step: time at the torque limit, feet down, friction use, edge contacts, each
  /// stance's slip (the integral of the contact point's horizontal material velocity), self
  /// collisions.
  void MeasureStep(const RobotState& st, double t_now) {
    ++metric_steps_;
    bool at_limit = false;
    for (int j = 0; j < kNumJoints; ++j) {
      at_limit = at_limit || std::abs(st.tau(j)) >= o_.torque_limit_ratio * model_.effort_limit(j);
    }
    if (at_limit) ++torque_limit_steps_;
    int down = 0;
    spot_kinematics::ForwardKinematics(model_, data_, st.base, st.q);  // axis_world
    for (std::size_t L = 0; L < static_cast<std::size_t>(kNumLegs); ++L) {
      down += st.foot_contact[L] ? 1 : 0;
      const Eigen::Vector3d& f = st.foot_force[L];
      if (st.foot_contact[L] && f.norm() > o_.friction_ratio_min_normal) {
        res_.max_friction_ratio = std::max(res_.max_friction_ratio, st.foot_friction_ratio[L]);
      }
      // Off the top: a foot pushed more sideways than mu allows on a horizontal top is on a
      // stone's edge or side (its contact normal is tilted).
      if (st.foot_contact[L] && f.z() > o_.friction_ratio_min_normal &&
          f.head<2>().norm() > sim_.options().contact.friction * f.z() * 1.05) {
        res_.edge_contact_time += dt_;
      }
      // Lower leg's angular velocity: base + the leg's three joint rates about their axes.
      Eigen::Vector3d w_ll = st.base_angular_velocity;
      const auto& bodies = model_.leg(spot_kinematics::kAllLegs[L]).bodies;
      for (int b = 0; b < 3; ++b) {
        const int body = bodies[static_cast<std::size_t>(b)];
        w_ll += data_.axis_world[static_cast<std::size_t>(body)] *
                st.v(model_.bodies[static_cast<std::size_t>(body)].q_index);
      }
      const Eigen::Vector3d v_centre = (st.foot_position[L] - prev_foot_[L]) / dt_;
      const Eigen::Vector3d v_material = v_centre - w_ll.cross(Eigen::Vector3d(0, 0, model_.foot_radius));
      prev_foot_[L] = st.foot_position[L];
      if (st.foot_contact[L]) {
        slip_acc_[L] += v_material.head<2>() * dt_;
        in_stance_[L] = true;
      } else if (in_stance_[L]) {
        in_stance_[L] = false;
        CloseStance(L);
      }
    }
    if (down <= 2) res_.time_two_or_fewer_feet += dt_;
    if (st.self_collision && !res_.self_collision_time) {
      res_.self_collision_time = t_now;
      res_.self_collision_links = st.self_collision_links;
    }
  }

  /// Falls: a link other than a foot on a stone or the pit floor, roll/pitch, body height.
  void CheckFailure(const RobotState& st, const TrajectorySample& ref, double t_now) {
    const Eigen::Matrix3d R = st.base.linear();
    const double roll = std::atan2(R(2, 1), R(2, 2)), pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
    res_.max_roll_pitch = std::max({res_.max_roll_pitch, std::abs(roll), std::abs(pitch)});
    const double z = st.base.translation().z();
    if (ref.base) {
      res_.max_height_error = std::max(res_.max_height_error, std::abs(z - ref.base->translation().z()));
    }
    if (!res_.failure_time) {
      for (const ForbiddenContact& c : sim_.forbidden_contacts()) {
        if (c.stone < 0) {
          Fail(RunStatus::kFell, t_now, c.link + " on the pit floor");
        } else {
          Fail(RunStatus::kFell, t_now, c.link + " touched stone '" + sim_.stones()[static_cast<std::size_t>(c.stone)].name() + "' at (" +
               std::to_string(c.point.x()) + ", " + std::to_string(c.point.y()) + ", " + std::to_string(c.point.z()) + ")");
        }
        break;
      }
    }
    if (res_.failure_time) return;
    if (std::abs(roll) > o_.max_roll_pitch || std::abs(pitch) > o_.max_roll_pitch) {
      Fail(RunStatus::kFell, t_now, "roll/pitch " + std::to_string(roll) + "/" + std::to_string(pitch) +
                                        " rad beyond " + std::to_string(o_.max_roll_pitch));
    } else if (ref.base && std::abs(z - ref.base->translation().z()) > o_.max_height_error) {
      Fail(RunStatus::kFell, t_now, "body height " + std::to_string(z) + " m, planned " +
                                        std::to_string(ref.base->translation().z()));
    } else if (z < lowest_stone_ + o_.min_body_height) {
      Fail(RunStatus::kFell, t_now, "body height " + std::to_string(z) + " m below " +
                                        std::to_string(lowest_stone_ + o_.min_body_height));
    }
  }

  /// Every planned foothold whose touchdown (+ landing_delay) has passed: where the foot is.
  void MeasureLandings(const RobotState& st, double t_now) {
    while (next_foothold_ < traj_.footholds.size() &&
           t_now + 1e-9 >= traj_.footholds[next_foothold_].touchdown_time + o_.landing_delay) {
      const PlannedFoothold& pf = traj_.footholds[next_foothold_];
      const auto L = static_cast<std::size_t>(spot_kinematics::LegIndex(pf.leg));
      FootholdResult fr;
      fr.leg = pf.leg;
      fr.stance_index = pf.stance_index;
      fr.planned_time = pf.touchdown_time;
      fr.measured_time = t_now;
      fr.touchdown_time = touchdown_[L];
      fr.planned = pf.contact;
      fr.actual = st.foot_position[L] - Eigen::Vector3d(0, 0, model_.foot_radius);
      fr.error = (fr.actual - fr.planned).norm();
      fr.error_xy = (fr.actual - fr.planned).head<2>().norm();
      fr.planned_stone = StoneAt(sim_.stones(), pf.contact);
      fr.stone = st.foot_stone[L];
      fr.in_contact = st.foot_contact[L];
      res_.max_landing_error = std::max(res_.max_landing_error, fr.error);
      res_.footholds.push_back(fr);
      touchdown_[L].reset();
      ++next_foothold_;
    }
  }

  LogRow LogRowOf(const RobotState& st, const TrajectorySample& ref, const ControllerOutput& ctl, double t_now) {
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
    row.contact_switch = sim_.sensors().foot_contact;
    row.tau = st.tau;
    row.foot_force = st.foot_force;
    row.contact = st.foot_contact;
    for (std::size_t L = 0; L < static_cast<std::size_t>(kNumLegs); ++L) {
      row.feet[L] = st.foot_position[L] - Eigen::Vector3d(0, 0, model_.foot_radius);
    }
    row.base_ref = ref.base;
    row.q_ref = ref.q;
    row.com = spot_kinematics::CenterOfMass(model_, data_, st.base, st.q);
    return row;
  }

  /// Every foot on its final foothold's stone within final_foot_tolerance (sets final_feet).
  bool FinalStanceReached(const RobotState& st, std::string* detail) {
    bool reached = traj_.final_feet.has_value();
    for (std::size_t L = 0; L < static_cast<std::size_t>(kNumLegs); ++L) {
      res_.final_feet[L] = st.foot_position[L] - Eigen::Vector3d(0, 0, model_.foot_radius);
      if (!traj_.final_feet) continue;
      const Eigen::Vector3d& want = (*traj_.final_feet)[L];
      const int stone = StoneAt(sim_.stones(), want);
      const double d = (res_.final_feet[L] - want).norm();
      if (d > o_.final_foot_tolerance || !st.foot_contact[L] || st.foot_stone[L] != stone) {
        if (reached) {
          *detail = std::string(spot_kinematics::LegName(spot_kinematics::kAllLegs[L])) + " is " +
                    std::to_string(d) + " m from its final foothold, " +
                    (st.foot_contact[L] ? "on stone " + std::to_string(st.foot_stone[L])
                                        : std::string("not in contact")) +
                    ", planned stone " + std::to_string(stone);
        }
        reached = false;
      }
    }
    return reached;
  }

  const Simulator& sim_;
  const JointTrajectory& traj_;
  const RunOptions& o_;
  RunResult& res_;
  const spot_kinematics::Model& model_;
  spot_kinematics::Data data_;
  double dt_;
  double lowest_stone_;
  double t_offset_ = 0.0, x_start_ = 0.0;
  long k_ = 0;  // control steps observed in the run
  long torque_limit_steps_ = 0, metric_steps_ = 0;
  double est_pos_sq_ = 0.0, est_vel_sq_ = 0.0;
  long est_samples_ = 0;
  std::array<Eigen::Vector2d, kNumLegs> slip_acc_{};
  std::array<bool, kNumLegs> in_stance_{};
  std::array<Eigen::Vector3d, kNumLegs> prev_foot_{};
  std::size_t next_foothold_ = 0;
  std::optional<long> stop_at_;
  std::array<std::optional<double>, kNumLegs> lifted_at_{};  // last time each foot left contact
  std::array<bool, kNumLegs> was_in_contact_{true, true, true, true};
  std::array<std::optional<double>, kNumLegs> touchdown_{};
};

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
  RunResult res = RunTrajectory(sim, traj, o, local);
  if (tracker && tracker_options.mpc && tracker->mpc_stats().solves > 0) {
    const spot_control::MpcTrackerStats& m = tracker->mpc_stats();
    res.mpc_solves = m.solves;
    res.mpc_inaccurate = m.inaccurate;
    res.mpc_failures = m.failures;
    res.mpc_solve_time_median = spot_io::Quantile(m.solve_times, 0.5);
    res.mpc_solve_time_p99 = spot_io::Quantile(m.solve_times, 0.99);
    res.mpc_solve_time_max = spot_io::Quantile(m.solve_times, 1.0);
  }
  return res;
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
  const double dt = sim.options().world.time_step;

  RunResult res;
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = spot_io::ThreadCpuSeconds();
  sim.reset(start, traj.q.front());
  RunMonitor monitor(sim, traj, o, res);
  ControllerOutput ctl;
  auto control = [&](double t_ref, bool hold) {
    ctl.estimate.reset();
    controller(sim.sensors(), t_ref, hold, ctl);
    if (!ctl.estimate) res.estimator_measured = false;
    sim.SetCommand(ctl.command);
  };
  // Settle at the first knot, then track the trajectory to its end (or post_failure_time past a
  // failure).
  const long settle_steps = std::lround(o.settle_time / dt);
  for (long i = 0; i < settle_steps; ++i) {
    control(traj.start_time(), /*hold=*/true);
    sim.step();
    monitor.MeasureEstimator(ctl.estimate);
  }
  monitor.BeginRun();
  const long run_steps = std::lround((traj.end_time() - traj.start_time()) / dt);
  const long progress_every = std::max(1L, std::lround(o.progress_interval / dt));
  long k = 0;
  for (; k <= run_steps; ++k) {
    control(traj.start_time() + k * dt, /*hold=*/false);
    if (k > 0) sim.step();
    monitor.MeasureEstimator(ctl.estimate);
    monitor.Observe(/*stepped=*/k > 0, ctl);
    if (o.on_progress && k % progress_every == 0) {
      o.on_progress(sim.ground_truth().time - monitor.t_offset(), traj.end_time());
    }
    if (monitor.ShouldStop()) break;
  }
  monitor.Finish();
  res.steps = settle_steps + k;
  res.sim_time = sim.ground_truth().time;
  res.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  res.cpu_time = spot_io::ThreadCpuSeconds() - cpu0;
  res.real_time_factor = res.wall_time > 0 ? res.sim_time / res.wall_time : 0.0;
  res.real_time_factor_cpu = res.cpu_time > 0 ? res.sim_time / res.cpu_time : 0.0;
  return res;
}

}  // namespace spot_sim

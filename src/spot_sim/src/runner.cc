#include "spot_sim/runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Geometry>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include "spot_sim/posture_feedback.h"

namespace spot_sim {

const char* toString(RunStatus s) {
  switch (s) {
    case RunStatus::kArrived: return "arrived";
    case RunStatus::kFell: return "fell";
    case RunStatus::kFailed: return "failed";
  }
  return "failed";
}

namespace {

bool insidePolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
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

int stoneAt(const std::vector<terrain_io::Stone>& stones, const Eigen::Vector3d& p) {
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

Vector12d feedforwardTorque(const spot_kinematics::Model& model, const Eigen::Isometry3d& base,
                            const Vector12d& q, const std::array<Eigen::Vector3d, 4>* forces,
                            double gravity) {
  thread_local std::unique_ptr<spot_kinematics::Data> data;
  if (!data) data = std::make_unique<spot_kinematics::Data>(model);
  spot_kinematics::computeKinematics(model, *data, base, q);
  // Joint rows of the static equation S tau = -J_com^T (m g_vec) - sum J_i^T f_i, g_vec = -g e_z.
  Vector12d tau = model.total_mass * gravity * data->com_jacobian.row(2).tail<12>().transpose();
  if (forces != nullptr) {
    for (int l = 0; l < kNumLegs; ++l) {
      const auto L = static_cast<std::size_t>(l);
      tau -= data->foot_jacobian[L].rightCols<12>().transpose() * (*forces)[L];
    }
  }
  return tau;
}

RunResult runTrajectory(Simulator& sim, const JointTrajectory& traj, const RunOptions& o) {
  traj.validate();
  Eigen::Isometry3d start;
  if (o.start_base) {
    start = *o.start_base;
  } else if (!traj.base.empty()) {
    start = traj.base.front();
  } else {
    throw std::invalid_argument("runTrajectory: the trajectory has no base pose; set start_base");
  }
  start.translation().z() += o.start_clearance;
  const SimOptions& so = sim.options();
  const double dt = so.world.time_step;
  const spot_kinematics::Model& model = sim.model();
  const double g = so.world.gravity;
  double lowest_stone = std::numeric_limits<double>::infinity();
  for (const auto& s : sim.stones()) lowest_stone = std::min(lowest_stone, s.z());
  if (sim.stones().empty()) lowest_stone = so.world.pit_floor_z;

  const long control_every_steps = std::max(1L, std::lround(1.0 / (so.controller.rate * dt)));
  RunResult res;
  const auto wall0 = std::chrono::steady_clock::now();
  sim.reset(start, traj.q.front());
  PostureFeedback posture(model, o, dt * static_cast<double>(control_every_steps));
  auto reference = [&](double t_ref) {
    TrajectorySample s = traj.sample(t_ref);
    posture.apply(t_ref, sim.state().base, s);
    Vector12d ff = Vector12d::Zero();
    if (so.controller.feedforward) {
      const RobotState& st = sim.state();
      ff = feedforwardTorque(model, st.base, st.q, s.contact_force ? &*s.contact_force : nullptr, g);
    }
    sim.setReference(s.q, s.v, ff);
  };
  const long settle_steps = std::lround(o.settle_time / dt);
  const TrajectorySample first = traj.sample(traj.startTime());
  for (long i = 0; i < settle_steps; ++i) {
    Vector12d ff = Vector12d::Zero();
    if (so.controller.feedforward) {
      const RobotState& st = sim.state();
      ff = feedforwardTorque(model, st.base, st.q,
                             first.contact_force ? &*first.contact_force : nullptr, g);
    }
    sim.setReference(traj.q.front(), Vector12d::Zero(), ff);
    sim.step();
  }
  const double t_offset = sim.state().time - traj.startTime();  // t_ref = sim time - offset
  const long run_steps = std::lround((traj.endTime() - traj.startTime()) / dt);
  const long control_every = std::max(1L, std::lround(1.0 / (so.controller.rate * dt)));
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
    const double t_ref = traj.startTime() + k * dt;
    if (k % control_every == 0) reference(t_ref);
    if (k > 0) sim.step();
    const RobotState& st = sim.state();
    const double t_now = st.time - t_offset;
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
      for (const ForbiddenContact& c : sim.forbiddenContacts()) {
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
      const auto L = static_cast<std::size_t>(spot_kinematics::legIndex(pf.leg));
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
      fr.planned_stone = stoneAt(sim.stones(), pf.contact);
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
      row.q = st.q;
      row.tau = st.tau;
      row.foot_force = st.foot_force;
      row.contact = st.foot_contact;
      for (int l = 0; l < kNumLegs; ++l) {
        const auto L = static_cast<std::size_t>(l);
        row.feet[L] = st.foot_position[L] - Eigen::Vector3d(0, 0, model.foot_radius);
      }
      res.log.push_back(row);
    }
    if (o.on_progress && k % progress_every == 0) o.on_progress(t_now, traj.endTime());
    if (stop_at && (*stop_at)-- <= 0) break;
  }
  const RobotState& st = sim.state();
  // Final stance.
  std::string final_detail;
  bool reached = traj.final_feet.has_value();
  for (int l = 0; l < kNumLegs; ++l) {
    const auto L = static_cast<std::size_t>(l);
    res.final_feet[L] = st.foot_position[L] - Eigen::Vector3d(0, 0, model.foot_radius);
    if (traj.final_feet) {
      const Eigen::Vector3d& want = (*traj.final_feet)[L];
      const int stone = stoneAt(sim.stones(), want);
      const double d = (res.final_feet[L] - want).norm();
      if (d > o.final_foot_tolerance || !st.foot_contact[L] || st.foot_stone[L] != stone) {
        if (reached) {
          final_detail = std::string(spot_kinematics::legName(spot_kinematics::kAllLegs[L])) +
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
      if (!insidePolygon(res.final_feet[static_cast<std::size_t>(l)].head<2>(), o.goal_polygon)) {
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
  res.real_time_factor = res.wall_time > 0 ? res.sim_time / res.wall_time : 0.0;
  return res;
}

}  // namespace spot_sim

#include "spot_pipeline/wbc_to_sim.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace spot_pipeline {

namespace {

// Index of the step containing time t: the last step with step_start <= t (0 before the first).
std::size_t StepAt(const std::vector<double>& step_start, double t) {
  const auto it = std::upper_bound(step_start.begin(), step_start.end(), t);
  return it == step_start.begin() ? 0 : static_cast<std::size_t>(it - step_start.begin()) - 1;
}

}  // namespace

spot_control::JointTrajectory JointTrajectoryFromWbc(const spot_wbc::GaitPlanResult& plan,
                                                 const std::vector<spot_wbc::DenseSample>& dense,
                                                 bool hold_last_forces) {
  if (dense.empty()) throw std::invalid_argument("JointTrajectoryFromWbc: no dense samples");
  if (plan.steps.empty()) throw std::invalid_argument("JointTrajectoryFromWbc: no steps");
  if (plan.specs.size() != plan.steps.size() || plan.step_start.size() != plan.steps.size()) {
    throw std::invalid_argument("JointTrajectoryFromWbc: specs, steps and step_start sizes differ (" +
                                std::to_string(plan.specs.size()) + ", " +
                                std::to_string(plan.steps.size()) + ", " +
                                std::to_string(plan.step_start.size()) + ")");
  }
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    if (plan.steps[k].solution.knots.empty()) {
      throw std::invalid_argument("JointTrajectoryFromWbc: step " + std::to_string(k) +
                                  " has no knots");
    }
  }
  spot_control::JointTrajectory out;
  const std::size_t n = dense.size();
  out.t.reserve(n);
  out.q.reserve(n);
  out.v.reserve(n);
  out.base.reserve(n);
  out.contact_force.reserve(n);
  out.in_contact.reserve(n);
  for (const spot_wbc::DenseSample& s : dense) {
    out.t.push_back(s.t);
    out.q.push_back(s.joints);
    out.v.push_back(s.v.tail<12>());
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = s.orientation.normalized().toRotationMatrix();
    base.translation() = s.position;
    out.base.push_back(base);

    const std::size_t k = StepAt(plan.step_start, s.t);
    const auto& knots = plan.steps[k].solution.knots;
    const double local = s.t - plan.step_start[k];
    // Knot interval [i, i+1] containing local time (clamped to the step's ends).
    std::size_t i = 0;
    while (i + 1 < knots.size() && knots[i + 1].t <= local) ++i;
    std::array<Eigen::Vector3d, 4> f;
    if (hold_last_forces && knots.size() >= 2 && i + 2 >= knots.size()) {
      // Knot N-2's forces act over the last interval (forward Euler) and are kept at knot N-1
      // (the end of the trajectory, which the runner holds afterwards).
      f = knots[knots.size() - 2].force;
    } else if (i + 1 < knots.size()) {
      const double dt = knots[i + 1].t - knots[i].t;
      const double a = dt > 0 ? std::clamp((local - knots[i].t) / dt, 0.0, 1.0) : 0.0;
      for (std::size_t l = 0; l < 4; ++l) f[l] = (1 - a) * knots[i].force[l] + a * knots[i + 1].force[l];
    } else {
      f = knots[i].force;
    }
    out.contact_force.push_back(f);
    std::array<bool, 4> contact = knots[i].contact;
    if (i + 1 < knots.size()) {
      for (std::size_t l = 0; l < 4; ++l) contact[l] = contact[l] && knots[i + 1].contact[l];
    }
    out.in_contact.push_back(contact);
  }
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    spot_control::PlannedFoothold fh;
    fh.leg = plan.specs[k].swing;
    fh.touchdown_time = plan.step_start[k] + plan.steps[k].solution.duration();
    fh.contact = plan.specs[k].end.feet[static_cast<std::size_t>(fh.leg)];
    fh.stance_index = static_cast<int>(k) + 1;
    out.footholds.push_back(fh);
  }
  out.final_feet = plan.specs.back().end.feet;
  return out;
}

}  // namespace spot_pipeline

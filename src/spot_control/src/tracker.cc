#include "spot_control/tracker.h"

#include <cmath>
#include <stdexcept>

#include "spot_control/feedforward.h"

namespace spot_control {

namespace {
const TrackerOptions& checked(const TrackerOptions& o) {
  if (!(o.kp >= 0) || !(o.kd >= 0) || !std::isfinite(o.kp) || !std::isfinite(o.kd)) {
    throw std::invalid_argument("TrackerOptions: kp and kd must be finite and >= 0");
  }
  if (!(o.rate > 0) || !std::isfinite(o.rate)) {
    throw std::invalid_argument("TrackerOptions: rate must be finite and > 0");
  }
  return o;
}
}  // namespace

TrajectoryTracker::TrajectoryTracker(const spot_kinematics::Model& model,
                                     const JointTrajectory& reference, const TrackerOptions& o)
    : model_(model),
      reference_(reference),
      options_(checked(o)),
      estimator_(model, o.estimator),
      posture_(model, o.posture, 1.0 / o.rate) {
  reference_.validate();
  command_.kp.setConstant(o.kp);
  command_.kd.setConstant(o.kd);
  command_.q = reference_.q.front();
}

void TrajectoryTracker::reset(const Eigen::Isometry3d& start_base, const SensorData& s) {
  estimator_.reset(start_base, s.q);
  posture_.reset();
  next_update_.reset();
  command_.q = reference_.q.front();
  command_.v.setZero();
  command_.tau_ff.setZero();
}

const JointCommand& TrajectoryTracker::update(const SensorData& s, double t_ref, bool hold) {
  const double t = hold ? reference_.start_time() : t_ref;
  const TrajectorySample planned = reference_.sample(t);
  const std::array<bool, kNumLegs>* schedule =
      options_.estimator_uses_schedule && planned.in_contact ? &*planned.in_contact : nullptr;
  estimator_.update(s, schedule);
  if (next_update_ && s.time + 1e-9 < *next_update_) return command_;
  next_update_ = (next_update_ ? *next_update_ : s.time) + 1.0 / options_.rate;
  if (*next_update_ <= s.time) next_update_ = s.time + 1.0 / options_.rate;
  const BaseEstimate& est = estimator_.estimate();
  TrajectorySample ref = planned;
  if (hold) {
    ref.q = reference_.q.front();
    ref.v.setZero();
  } else {
    posture_.apply(t, est.pose, ref);
  }
  command_.q = ref.q;
  command_.v = ref.v;
  command_.tau_ff.setZero();
  if (options_.feedforward) {
    command_.tau_ff = FeedforwardTorque(model_, est.pose, s.q,
                                        ref.contact_force ? &*ref.contact_force : nullptr,
                                        options_.gravity);
  }
  return command_;
}

}  // namespace spot_control

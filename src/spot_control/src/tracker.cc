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
  if (o.mpc && (!(o.mpc_rate > 0) || !std::isfinite(o.mpc_rate))) {
    throw std::invalid_argument("TrackerOptions: mpc_rate must be finite and > 0");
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
  if (o.mpc && !reference_.base.empty()) {
    mpc_ = std::make_unique<CentroidalMpc>(model.total_mass, o.mpc_options);
    mpc_data_ = std::make_unique<spot_kinematics::Data>(model);
  }
}

void TrajectoryTracker::reset(const Eigen::Isometry3d& start_base, const SensorData& s) {
  estimator_.reset(start_base, s.q);
  posture_.reset();
  next_update_.reset();
  command_.q = reference_.q.front();
  command_.v.setZero();
  command_.tau_ff.setZero();
  next_mpc_.reset();
  mpc_solution_.reset();
  mpc_forces_.reset();
  if (mpc_) mpc_->Reset();
}

void TrajectoryTracker::UpdateMpc(const SensorData& s, double t_ref) {
  const BaseEstimate& est = estimator_.estimate();
  spot_kinematics::Data& data = *mpc_data_;
  CentroidalHorizon hz =
      CentroidalHorizonFromTrajectory(model_, data, reference_, t_ref, options_.mpc_options);
  // The first interval's contacts are the feet the estimator has in stance (switch and
  // schedule); a foot in stance from now on stands where the estimator has it.
  std::array<bool, kNumLegs> continuing = est.stance;
  for (std::size_t k = 0; k + 1 < hz.knots.size(); ++k) {
    CentroidalKnot& kn = hz.knots[k];
    for (std::size_t l = 0; l < kNumLegs; ++l) {
      if (k == 0) kn.contact[l] = est.stance[l];
      continuing[l] = continuing[l] && kn.contact[l];
      if (continuing[l]) kn.foot[l] = est.feet[l] - model_.foot_radius * Eigen::Vector3d::UnitZ();
    }
  }
  Eigen::Matrix<double, 18, 1> v;
  v << est.linear_velocity, est.angular_velocity, s.v;
  const CentroidalState x0 = CentroidalStateOf(model_, data, est.pose, s.q, v);
  const CentroidalMpcResult r = mpc_->Solve(x0, hz);
  ++mpc_stats_.solves;
  mpc_stats_.solve_times.push_back(r.total_time);
  mpc_stats_.iterations.push_back(r.qp_iterations);
  if (r.status == MpcStatus::kInaccurate) ++mpc_stats_.inaccurate;
  if (!r.is_success()) {
    ++mpc_stats_.failures;
    mpc_solution_.reset();
    return;
  }
  mpc_solution_ = r.forces.front();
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
    const std::array<Eigen::Vector3d, 4>* forces = ref.contact_force ? &*ref.contact_force : nullptr;
    mpc_forces_.reset();
    if (mpc_ && !hold) {
      if (!next_mpc_ || s.time + 1e-9 >= *next_mpc_) {
        next_mpc_ = (next_mpc_ ? *next_mpc_ : s.time) + 1.0 / options_.mpc_rate;
        if (*next_mpc_ <= s.time) next_mpc_ = s.time + 1.0 / options_.mpc_rate;
        UpdateMpc(s, t);
      }
      if (mpc_solution_) {
        mpc_forces_ = *mpc_solution_;
        for (std::size_t l = 0; l < kNumLegs; ++l) {
          if (!est.stance[l]) (*mpc_forces_)[l].setZero();
        }
        forces = &*mpc_forces_;
      }
    }
    command_.tau_ff = FeedforwardTorque(model_, est.pose, s.q, forces, options_.gravity);
  }
  return command_;
}

}  // namespace spot_control

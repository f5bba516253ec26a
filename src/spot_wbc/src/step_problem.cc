#include "spot_wbc/step_problem.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <spot_io/cpu_time.h>
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/kinematics.h"
#include "spot_wbc/constraints/dynamics_constraints.h"
#include "spot_wbc/constraints/kinematic_constraints.h"
#include "spot_wbc/rotation.h"
#include "infinity.h"

namespace spot_wbc {
namespace {

using internal::kInf;
constexpr double kPi = 3.14159265358979323846;
using Vector18 = Eigen::Matrix<double, 18, 1>;

double WrapAngle(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a < -kPi) a += 2.0 * kPi;
  return a;
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void CheckOptions(const WbcOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("WbcOptions: " + what); };
  if (o.knots < 4) bad("knots must be >= 4, got " + std::to_string(o.knots));
  if (!(o.duration > 0.0) || !std::isfinite(o.duration)) bad("duration must be > 0");
  if (!(o.mu >= 0.0) || !std::isfinite(o.mu)) bad("mu must be >= 0");
  if (!(o.h_min_factor > 0.0) || !(o.h_max_factor >= o.h_min_factor)) bad("h factors");
  if (!(o.total_time_slack >= 0.0)) bad("total_time_slack must be >= 0");
  if (!(o.force_max_factor > 0.0)) bad("force_max_factor must be > 0");
  if (!(o.orientation_bound > 0.0) || o.orientation_bound >= 1.0) bad("orientation_bound in (0, 1)");
  if (!(o.com_margin >= 0.0)) bad("com_margin must be >= 0");
  if (!(o.min_clearance >= 0.0) || !(o.mid_clearance >= 0.0)) bad("clearances must be >= 0");
  if (!std::isfinite(o.torque_limit_ratio)) bad("torque_limit_ratio must be finite");
  if (!(o.weights.angular_momentum_rate >= 0.0) || !std::isfinite(o.weights.angular_momentum_rate)) {
    bad("weights.angular_momentum_rate must be finite and >= 0");
  }
  if (o.liftoff_knot < 1 || o.liftoff_knot > o.knots / 2) {
    bad("liftoff_knot must be in [1, knots / 2], got " + std::to_string(o.liftoff_knot));
  }
  if (o.landing_knots < 0 || o.knots - 1 - o.landing_knots <= o.knots / 2) {
    bad("landing_knots must be in [0, knots - 2 - knots / 2], got " + std::to_string(o.landing_knots));
  }
}

}  // namespace

double StepSolution::duration() const {
  double s = 0.0;
  for (double x : h) s += x;
  return s;
}

const char* ToString(HessianModel m) {
  return m == HessianModel::kExact ? "exact" : "partial";
}

const char* ToString(StepStatus s) {
  switch (s) {
    case StepStatus::kSuccess: return "success";
    case StepStatus::kInfeasible: return "infeasible";
    case StepStatus::kNotConverged: return "not_converged";
  }
  return "not_converged";
}

std::string StepResult::message() const {
  if (is_success()) return "success";
  std::ostringstream os;
  os << ToString(status) << " (" << ipopt_status << ")";
  for (std::size_t i = 0; i < violated.size(); ++i) {
    os << (i == 0 ? ": " : "; ") << violated[i].group << " violated by " << violated[i].violation
       << " (row " << violated[i].row << ")";
  }
  return os.str();
}

StepProblem::StepProblem(const spot_kinematics::Model& model, const CentroidalChain& chain,
                         const StepSpec& spec, const WbcOptions& options)
    : model_(model), chain_(chain), spec_(spec), options_(options) {
  CheckOptions(options_);
  const int sw = spot_kinematics::LegIndex(spec_.swing);
  for (int l = 0; l < kNumLegs; ++l) {
    const auto& a = spec_.start.feet[static_cast<std::size_t>(l)];
    const auto& b = spec_.end.feet[static_cast<std::size_t>(l)];
    if (!finite(a) || !finite(b)) throw std::invalid_argument("StepSpec: non-finite foothold");
    if (l != sw && (a - b).norm() > 1e-9) {
      throw std::invalid_argument("StepSpec: stance foot " +
                                  std::string(spot_kinematics::LegName(static_cast<Leg>(l))) +
                                  " moves; only the swing foot may");
    }
  }
  if (!spec_.start.q.allFinite() || !spec_.end.q.allFinite() || !finite(spec_.start.body.xyz) ||
      !finite(spec_.end.body.xyz) || !std::isfinite(spec_.start.body.yaw) ||
      !std::isfinite(spec_.end.body.yaw)) {
    throw std::invalid_argument("StepSpec: non-finite stance state");
  }
  heading_ = spec_.start.body.yaw + 0.5 * WrapAngle(spec_.end.body.yaw - spec_.start.body.yaw);
  heading_rotation_ = YawRotation(heading_);

  const int N = options_.knots;
  contact_.assign(static_cast<std::size_t>(N), {true, true, true, true});
  on_foothold_ = contact_;
  contact_points_.assign(static_cast<std::size_t>(N), spec_.start.feet);
  polygons_.resize(static_cast<std::size_t>(N));
  const int touchdown = N - 1 - options_.landing_knots;  // first knot on the new foothold
  for (int n = 0; n < N; ++n) {
    auto& pts = contact_points_[static_cast<std::size_t>(n)];
    if (n >= touchdown) pts = spec_.end.feet;
    const auto s = static_cast<std::size_t>(sw);
    if (n >= options_.liftoff_knot && n < touchdown) on_foothold_[static_cast<std::size_t>(n)][s] = false;
    contact_[static_cast<std::size_t>(n)][s] = on_foothold_[static_cast<std::size_t>(n)][s];
    // WbcOptions::unload_at_switch: no force at the last knot before lift-off and at the
    // touchdown knot (the foot is on its foothold there, unloaded).
    if (options_.unload_at_switch && ((options_.liftoff_knot >= 2 && n == options_.liftoff_knot - 1) ||
                                      (options_.landing_knots >= 1 && n == touchdown))) {
      contact_[static_cast<std::size_t>(n)][s] = false;
    }
    std::vector<Eigen::Vector2d> p2;
    for (int l = 0; l < kNumLegs; ++l) {
      if (contact_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)]) p2.push_back(pts[static_cast<std::size_t>(l)].head<2>());
    }
    polygons_[static_cast<std::size_t>(n)] = ConvexHull(p2);
  }
  BuildVariables();
  // The reference needs the variable layout (CompleteGuess); build it before the costs.
  {
    std::vector<Vector18> q(static_cast<std::size_t>(N));
    q.front() = EndConfiguration(spec_.start);
    q.back() = EndConfiguration(spec_.end);
    // Body shift toward the stance triangle's centroid (computed at the interior knots).
    const auto& tri = polygons_[static_cast<std::size_t>(N / 2)];
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& v : tri) centroid += v;
    centroid /= static_cast<double>(tri.size());
    const Eigen::Vector3d swing_from = spec_.start.feet[static_cast<std::size_t>(sw)];
    const Eigen::Vector3d swing_to = spec_.end.feet[static_cast<std::size_t>(sw)];
    const double z_top = std::max(swing_from.z(), swing_to.z());
    for (int n = 1; n < N - 1; ++n) {
      const double s = static_cast<double>(n) / (N - 1);
      Vector18 qn = (1.0 - s) * q.front() + s * q.back();
      const Eigen::Vector3d c0 = chain_.CenterOfMass<double>(heading_rotation_, q.front().data(),
                                                              q.front().data() + 3, q.front().data() + 6);
      const Eigen::Vector3d c1 = chain_.CenterOfMass<double>(heading_rotation_, q.back().data(),
                                                              q.back().data() + 3, q.back().data() + 6);
      const Eigen::Vector2d c = ((1.0 - s) * c0 + s * c1).head<2>();
      qn.head<2>() += 0.6 * (centroid - c);
      Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
      base.translation() = qn.head<3>();
      base.linear() = heading_rotation_ * RotationExp<double>(qn.segment<3>(3));
      for (int l = 0; l < kNumLegs; ++l) {
        Eigen::Vector3d contact_pt = spec_.start.feet[static_cast<std::size_t>(l)];
        if (l == sw) {
          // Arc over the air knots: u = 0 at the last contact knot, 1 at knot N-1.
          const int k0 = options_.liftoff_knot - 1, k1 = N - 1 - options_.landing_knots;
          const double u = std::clamp(static_cast<double>(n - k0) / (k1 - k0), 0.0, 1.0);
          contact_pt = (1.0 - u) * swing_from + u * swing_to;
          contact_pt.z() = z_top + (options_.mid_clearance + 0.03) * std::sin(kPi * u);
          if (u == 0.0) contact_pt = swing_from;
          if (u == 1.0) contact_pt = swing_to;
        }
        const Eigen::Vector3d target = spot_kinematics::FootTargetFromContact(model_, contact_pt);
        const auto ik = spot_kinematics::LegInverseKinematics(
            model_, static_cast<Leg>(l), base.inverse() * target, spot_kinematics::KneeBranch::kBackward, 1e-9);
        if (ik.is_success()) qn.segment<3>(6 + 3 * l) = ik.q;
      }
      q[static_cast<std::size_t>(n)] = qn;
    }
    const double h0 = std::clamp(options_.duration / (N - 1),
                                 options_.h_min_factor * options_.duration / N,
                                 options_.h_max_factor * options_.duration / N);
    reference_ = CompleteGuess(q, std::vector<double>(static_cast<std::size_t>(N - 1), h0));
  }
  problem_.SetX(reference_);
  // Fixed values must be exact: re-apply the end configurations and rd_0z = 0.
  auto& qs = problem_.Variables("q");
  for (int i = 0; i < kQSize; ++i) {
    qs.Fix(kQSize * 0 + i, reference_(layout_.q(0, i)));
    qs.Fix(kQSize * (N - 1) + i, reference_(layout_.q(N - 1, i)));
  }
  if (options_.rest_at_ends) {
    auto& rds = problem_.Variables("rd");
    auto& rdds = problem_.Variables("rdd");
    auto& Hs = problem_.Variables("H");
    auto& Hds = problem_.Variables("Hd");
    for (int c = 0; c < 3; ++c) {
      for (int n : {0, N - 1}) {
        rds.Fix(3 * n + c, 0.0);
        rdds.Fix(3 * n + c, 0.0);
        Hds.Fix(3 * n + c, 0.0);
      }
      Hs.Fix(3 * (N - 1) + c, 0.0);
    }
  }
  BuildConstraints();
  BuildCosts();
}

Vector18 StepProblem::EndConfiguration(const StanceState& s) const {
  Vector18 q;
  q.head<3>() = s.body.xyz;
  q.segment<3>(3) = Eigen::Vector3d(0.0, 0.0, WrapAngle(s.body.yaw - heading_));
  q.tail<12>() = s.q;
  return q;
}

void StepProblem::BuildVariables() {
  const int N = options_.knots;
  auto q = std::make_shared<nlp::VariableSet>("q", N * kQSize);
  auto v = std::make_shared<nlp::VariableSet>("v", N * kVSize);
  auto h = std::make_shared<nlp::VariableSet>("h", N - 1);
  auto f = std::make_shared<nlp::VariableSet>("f", N * 12);
  auto r = std::make_shared<nlp::VariableSet>("r", N * 3);
  auto rd = std::make_shared<nlp::VariableSet>("rd", N * 3);
  auto rdd = std::make_shared<nlp::VariableSet>("rdd", N * 3);
  auto H = std::make_shared<nlp::VariableSet>("H", N * 3);
  auto Hd = std::make_shared<nlp::VariableSet>("Hd", N * 3);
  for (int n = 0; n < N; ++n) {
    for (int i = 0; i < 3; ++i) q->SetBounds(kQSize * n + 3 + i, -options_.orientation_bound, options_.orientation_bound);
    for (int j = 0; j < 12; ++j) {
      q->SetBounds(kQSize * n + 6 + j, model_.q_lower(j), model_.q_upper(j));
      v->SetBounds(kVSize * n + 6 + j, -model_.velocity_limit(j), model_.velocity_limit(j));
    }
    for (int l = 0; l < kNumLegs; ++l) {
      if (contact_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)]) {
        f->SetBounds(12 * n + 3 * l + 2, 0.0, options_.force_max_factor);
      } else {
        for (int c = 0; c < 3; ++c) f->Fix(12 * n + 3 * l + c, 0.0);
      }
    }
  }
  for (int n = 0; n < N - 1; ++n) {
    h->SetBounds(n, options_.h_min_factor * options_.duration / N,
                 options_.h_max_factor * options_.duration / N);
  }
  // CoM height (paper: r_z >= 0.5 q_{0,z}, here relative to the mean stance foothold).
  double zmean = 0.0;
  for (const auto& p : spec_.start.feet) zmean += p.z() / kNumLegs;
  {
    spot_kinematics::Data data(model_);
    const double c0z = spot_kinematics::CenterOfMass(model_, data, spec_.start.body.transform(), spec_.start.q).z();
    const double lo = zmean + options_.com_height_factor * (c0z - zmean);
    for (int n = 0; n < N; ++n) r->SetBounds(3 * n + 2, lo, kInf);
  }
  rd->Fix(2, 0.0);  // paper constraint 9: initial CoM z velocity 0
  if (options_.rest_at_ends) {  // WbcOptions::rest_at_ends: at rest and in equilibrium
    for (int c = 0; c < 3; ++c) {
      for (int n : {0, N - 1}) {
        rd->Fix(3 * n + c, 0.0);
        rdd->Fix(3 * n + c, 0.0);
        Hd->Fix(3 * n + c, 0.0);
      }
      H->Fix(3 * (N - 1) + c, 0.0);
    }
  }
  for (const auto& s : {q, v, h, f, r, rd, rdd, H, Hd}) problem_.AddVariableSet(s);
  layout_.knots = N;
  layout_.q0 = q->offset();
  layout_.v0 = v->offset();
  layout_.h0 = h->offset();
  layout_.f0 = f->offset();
  layout_.r0 = r->offset();
  layout_.rd0 = rd->offset();
  layout_.rdd0 = rdd->offset();
  layout_.H0 = H->offset();
  layout_.Hd0 = Hd->offset();
}

void StepProblem::BuildConstraints() {
  const int N = options_.knots;
  const int sw = spot_kinematics::LegIndex(spec_.swing);
  const double T = options_.duration;
  problem_.AddConstraintSet(std::make_shared<TotalTimeConstraint>(
      layout_, (1.0 - options_.total_time_slack) * T, (1.0 + options_.total_time_slack) * T));
  std::vector<int> interior;
  for (int n = 1; n < N - 1; ++n) interior.push_back(n);
  problem_.AddConstraintSet(std::make_shared<OrientationConstraint>(layout_, interior, options_.orientation_bound));
  problem_.AddConstraintSet(std::make_shared<VelocityConstraint>(layout_, heading_rotation_));
  problem_.AddConstraintSet(std::make_shared<FrictionConeConstraint>(layout_, contact_, options_.mu));
  std::vector<bool> q_fixed(static_cast<std::size_t>(N), false);
  q_fixed.front() = q_fixed.back() = true;
  // HessianModel::kPartial leaves the kinematic chain's second derivatives out.
  const bool chain_hessian = options_.hessian == HessianModel::kExact;
  auto com = std::make_shared<ComKinematicsConstraint>(layout_, chain_, heading_rotation_, q_fixed);
  auto momentum = std::make_shared<CentroidalMomentumConstraint>(layout_, chain_, heading_rotation_, q_fixed);
  com->set_hessian_enabled(chain_hessian);
  momentum->set_hessian_enabled(chain_hessian);
  problem_.AddConstraintSet(com);
  problem_.AddConstraintSet(momentum);
  problem_.AddConstraintSet(std::make_shared<ComDynamicsConstraint>(layout_, contact_));
  problem_.AddConstraintSet(std::make_shared<AngularMomentumDynamicsConstraint>(layout_, contact_, contact_points_));
  std::vector<FootTarget> stance, swing;
  const double z_top = std::max(spec_.start.feet[static_cast<std::size_t>(sw)].z(), spec_.end.feet[static_cast<std::size_t>(sw)].z());
  for (int n : interior) {
    for (int l = 0; l < kNumLegs; ++l) {
      FootTarget t;
      t.knot = n;
      t.leg = l;
      if (l == sw && n < options_.liftoff_knot) {
        // Still on its old foothold (shift phase before lift-off).
        t.position = spot_kinematics::FootTargetFromContact(model_, spec_.start.feet[static_cast<std::size_t>(l)]);
        stance.push_back(t);
      } else if (l == sw && n >= N - 1 - options_.landing_knots) {
        // Already on its new foothold (shift phase after touchdown).
        t.position = spot_kinematics::FootTargetFromContact(model_, spec_.end.feet[static_cast<std::size_t>(l)]);
        stance.push_back(t);
      } else if (l == sw) {
        t.min_sole_z = z_top + (n == N / 2 ? options_.mid_clearance : options_.min_clearance);
        swing.push_back(t);
      } else {
        t.position = spot_kinematics::FootTargetFromContact(model_, spec_.start.feet[static_cast<std::size_t>(l)]);
        stance.push_back(t);
      }
    }
  }
  auto stance_set = std::make_shared<StanceFootConstraint>(layout_, chain_, heading_rotation_, stance);
  auto swing_set = std::make_shared<SwingClearanceConstraint>(layout_, chain_, heading_rotation_, swing);
  stance_set->set_hessian_enabled(chain_hessian);
  swing_set->set_hessian_enabled(chain_hessian);
  problem_.AddConstraintSet(stance_set);
  problem_.AddConstraintSet(swing_set);
  problem_.AddConstraintSet(std::make_shared<SupportPolygonConstraint>(layout_, polygons_, options_.com_margin));
  if (options_.torque_limit_ratio > 0.0) {
    std::vector<TorqueTarget> torque;
    for (int n = 0; n < N; ++n) {
      for (int l = 0; l < kNumLegs; ++l) {
        if (!contact_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)]) continue;
        torque.push_back({n, l, q_fixed[static_cast<std::size_t>(n)]});
      }
    }
    auto jt = std::make_shared<JointTorqueConstraint>(
        layout_, chain_, heading_rotation_, torque, model_.effort_limit, options_.torque_limit_ratio, kGravity);
    // Its second derivatives are those of the kinematic chain too: left out in the partial model.
    jt->set_hessian_enabled(chain_hessian);
    problem_.AddConstraintSet(jt);
  }
}

void StepProblem::BuildCosts() {
  const int N = options_.knots;
  const CostWeights& w = options_.weights;
  auto posture = std::make_shared<nlp::QuadraticCost>("posture");
  auto velocity = std::make_shared<nlp::QuadraticCost>("velocity");
  auto force = std::make_shared<nlp::QuadraticCost>("force");
  for (int n = 0; n < N; ++n) {
    const double e = (n == 0 || n == N - 1) ? w.end_factor : 1.0;
    for (int i = 0; i < kQSize; ++i) {
      const double wi = i < 3 ? w.base_position : (i < 6 ? w.base_orientation : w.joint);
      posture->AddTerm(layout_.q(n, i), e * wi, reference_(layout_.q(n, i)));
    }
    for (int i = 0; i < kVSize; ++i) {
      const double wi = i < 3 ? w.base_linear_velocity : (i < 6 ? w.base_angular_velocity : w.joint_velocity);
      velocity->AddTerm(layout_.v(n, i), wi, 0.0);
    }
    if (w.force > 0.0) {
      for (int l = 0; l < kNumLegs; ++l) {
        if (!contact_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)]) continue;
        for (int c = 0; c < 3; ++c) force->AddTerm(layout_.f(n, l, c), w.force, 0.0);
      }
    }
  }
  problem_.AddCost(posture);
  problem_.AddCost(velocity);
  if (force->terms() > 0) problem_.AddCost(force);
  if (w.angular_momentum_rate > 0.0) {
    auto moment = std::make_shared<nlp::QuadraticCost>("moment");
    for (int n = 0; n < N; ++n) {
      for (int c = 0; c < 3; ++c) moment->AddTerm(layout_.Hd(n, c), w.angular_momentum_rate, 0.0);
    }
    problem_.AddCost(moment);
  }
}

Eigen::VectorXd StepProblem::CompleteGuess(const std::vector<Vector18>& q, const std::vector<double>& h,
                                           const Eigen::MatrixXd* forces) const {
  const int N = layout_.knots;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(problem_.NumVariables());
  const double m = chain_.total_mass;
  std::vector<Vector18> v(static_cast<std::size_t>(N), Vector18::Zero());
  for (int n = 0; n < N; ++n) x.segment<kQSize>(layout_.q(n, 0)) = q[static_cast<std::size_t>(n)];
  for (int n = 0; n + 1 < N; ++n) {
    x(layout_.h(n)) = h[static_cast<std::size_t>(n)];
    const Vector18& a = q[static_cast<std::size_t>(n)];
    const Vector18& b = q[static_cast<std::size_t>(n + 1)];
    const double hn = h[static_cast<std::size_t>(n)];
    Vector18& vn = v[static_cast<std::size_t>(n)];
    vn.head<3>() = (b.head<3>() - a.head<3>()) / hn;
    const Eigen::Matrix3d dR = RotationExp<double>(b.segment<3>(3)) * RotationExp<double>(a.segment<3>(3)).transpose();
    vn.segment<3>(3) = heading_rotation_ * RotationLog(dR) / hn;
    vn.tail<12>() = (b.tail<12>() - a.tail<12>()) / hn;
  }
  std::vector<Eigen::Vector3d> r(static_cast<std::size_t>(N)), Hm(static_cast<std::size_t>(N));
  for (int n = 0; n < N; ++n) {
    const Vector18& qn = q[static_cast<std::size_t>(n)];
    r[static_cast<std::size_t>(n)] = chain_.CenterOfMass<double>(heading_rotation_, qn.data(), qn.data() + 3, qn.data() + 6);
    Hm[static_cast<std::size_t>(n)] = chain_.AngularMomentum<double>(heading_rotation_, qn.data() + 3, qn.data() + 6,
                                                v[static_cast<std::size_t>(n)].data()) / m;
    x.segment<kVSize>(layout_.v(n, 0)) = v[static_cast<std::size_t>(n)];
    x.segment<3>(layout_.r(n, 0)) = r[static_cast<std::size_t>(n)];
    x.segment<3>(layout_.H(n, 0)) = Hm[static_cast<std::size_t>(n)];
  }
  std::vector<Eigen::Vector3d> rd(static_cast<std::size_t>(N), Eigen::Vector3d::Zero()), rdd(static_cast<std::size_t>(N), Eigen::Vector3d::Zero());
  for (int n = 0; n + 1 < N; ++n) {
    const double hn = h[static_cast<std::size_t>(n)];
    rd[static_cast<std::size_t>(n)] = (r[static_cast<std::size_t>(n + 1)] - r[static_cast<std::size_t>(n)]) / hn;
    x.segment<3>(layout_.Hd(n, 0)) = (Hm[static_cast<std::size_t>(n + 1)] - Hm[static_cast<std::size_t>(n)]) / hn;
  }
  for (int n = 0; n + 1 < N; ++n) {
    rdd[static_cast<std::size_t>(n)] = (rd[static_cast<std::size_t>(n + 1)] - rd[static_cast<std::size_t>(n)]) / h[static_cast<std::size_t>(n)];
  }
  for (int n = 0; n < N; ++n) {
    x.segment<3>(layout_.rd(n, 0)) = rd[static_cast<std::size_t>(n)];
    x.segment<3>(layout_.rdd(n, 0)) = rdd[static_cast<std::size_t>(n)];
    int k = 0;
    for (int l = 0; l < kNumLegs; ++l) k += contact_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)] ? 1 : 0;
    for (int l = 0; l < kNumLegs; ++l) {
      if (!contact_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)]) continue;
      if (forces != nullptr) {
        x.segment<3>(layout_.f(n, l, 0)) = forces->block<1, 3>(n, 3 * l).transpose();
      } else {
        const Eigen::Vector3d a = rdd[static_cast<std::size_t>(n)] / kGravity + Eigen::Vector3d(0, 0, 1);
        Eigen::Vector3d fl = a / k;
        fl.z() = std::clamp(fl.z(), 0.0, options_.force_max_factor);
        x.segment<3>(layout_.f(n, l, 0)) = fl;
      }
    }
  }
  return x;
}

Eigen::VectorXd StepProblem::ShiftedGuess(const StepProblem& prev, const Eigen::VectorXd& px) const {
  const int N = layout_.knots;
  if (prev.layout_.knots != N || prev.spec_.swing != spec_.swing) {
    throw std::invalid_argument("ShiftedGuess: previous step has other knots or swing leg");
  }
  const Eigen::Matrix3d rot = heading_rotation_ * prev.heading_rotation_.transpose();
  std::vector<Vector18> q(static_cast<std::size_t>(N));
  std::vector<double> h(static_cast<std::size_t>(N - 1));
  Eigen::MatrixXd f(N, 12);
  for (int n = 0; n < N; ++n) {
    Vector18 ref = reference_.segment<kQSize>(layout_.q(n, 0));
    if (n > 0 && n < N - 1) {
      const Vector18 dev = px.segment<kQSize>(prev.layout_.q(n, 0)) - prev.reference_.segment<kQSize>(prev.layout_.q(n, 0));
      ref.head<3>() += rot * dev.head<3>();
      ref.tail<15>() += dev.tail<15>();
      for (int i = 0; i < 3; ++i) ref(3 + i) = std::clamp(ref(3 + i), -options_.orientation_bound, options_.orientation_bound);
      for (int j = 0; j < 12; ++j) ref(6 + j) = std::clamp(ref(6 + j), model_.q_lower(j), model_.q_upper(j));
    }
    q[static_cast<std::size_t>(n)] = ref;
    for (int l = 0; l < kNumLegs; ++l) {
      const Eigen::Vector3d fl = px.segment<3>(prev.layout_.f(n, l, 0));
      f.block<1, 3>(n, 3 * l) = (rot * fl).transpose();
    }
    if (n + 1 < N) h[static_cast<std::size_t>(n)] = px(prev.layout_.h(n));
  }
  return CompleteGuess(q, h, &f);
}

StepSolution StepProblem::Extract(const Eigen::VectorXd& x) const {
  const int N = layout_.knots;
  const double m = chain_.total_mass;
  const double mg = m * kGravity;
  StepSolution s;
  s.heading = heading_;
  double t = 0.0;
  for (int n = 0; n < N; ++n) {
    KnotState k;
    k.t = t;
    if (n + 1 < N) {
      s.h.push_back(x(layout_.h(n)));
      t += x(layout_.h(n));
    }
    k.position = x.segment<3>(layout_.p(n, 0));
    k.phi = x.segment<3>(layout_.phi(n, 0));
    k.orientation = Eigen::Quaterniond(heading_rotation_ * RotationExp<double>(k.phi)).normalized();
    k.joints = x.segment<12>(layout_.joint(n, 0));
    k.v = x.segment<kVSize>(layout_.v(n, 0));
    for (int l = 0; l < kNumLegs; ++l) {
      k.force[static_cast<std::size_t>(l)] = mg * x.segment<3>(layout_.f(n, l, 0));
      k.contact[static_cast<std::size_t>(l)] = on_foothold_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)];
      k.loaded[static_cast<std::size_t>(l)] = contact_[static_cast<std::size_t>(n)][static_cast<std::size_t>(l)];
    }
    k.com = x.segment<3>(layout_.r(n, 0));
    k.com_velocity = x.segment<3>(layout_.rd(n, 0));
    k.com_acceleration = x.segment<3>(layout_.rdd(n, 0));
    k.angular_momentum = m * x.segment<3>(layout_.H(n, 0));
    k.angular_momentum_rate = m * x.segment<3>(layout_.Hd(n, 0));
    s.knots.push_back(k);
  }
  return s;
}

std::vector<nlp::GroupViolation> StepProblem::CheckEndStates() const {
  std::vector<nlp::GroupViolation> out;
  const int N = layout_.knots;
  const double tol = options_.end_state_tol;
  auto report = [&](const std::string& group, double violation, int row) {
    if (violation > tol) {
      auto it = std::find_if(out.begin(), out.end(), [&](const nlp::GroupViolation& g) { return g.group == group; });
      if (it == out.end()) {
        out.push_back({group, violation, row});
      } else if (violation > it->violation) {
        it->violation = violation;
        it->row = row;
      }
    }
  };
  const int ends[2] = {0, N - 1};
  for (int e = 0; e < 2; ++e) {
    const int n = ends[e];
    const StanceState& st = e == 0 ? spec_.start : spec_.end;
    const Vector18 q = reference_.segment<kQSize>(layout_.q(n, 0));
    for (int j = 0; j < 12; ++j) {
      report("end_state:joint_limits", std::max({model_.q_lower(j) - q(6 + j), q(6 + j) - model_.q_upper(j), 0.0}), n);
    }
    report("end_state:orientation", q.segment<3>(3).norm() - options_.orientation_bound, n);
    for (int l = 0; l < kNumLegs; ++l) {
      const Eigen::Vector3d p = chain_.FootPosition<double>(l, heading_rotation_, q.data(), q.data() + 3, q.data() + 6 + 3 * l);
      const Eigen::Vector3d target = spot_kinematics::FootTargetFromContact(model_, st.feet[static_cast<std::size_t>(l)]);
      report("end_state:stance_feet", (p - target).norm(), n);
    }
    const Eigen::Vector3d c = chain_.CenterOfMass<double>(heading_rotation_, q.data(), q.data() + 3, q.data() + 6);
    report("end_state:support_polygon", options_.com_margin - PolygonMargin(polygons_[static_cast<std::size_t>(n)], c.head<2>()), n);
  }
  // The interior polygon must admit a point at distance com_margin from every edge: for a
  // triangle that is its inradius 2A / perimeter.
  const auto& tri = polygons_[static_cast<std::size_t>(N / 2)];
  double area2 = 0.0, perim = 0.0;
  for (std::size_t i = 0; i < tri.size(); ++i) {
    const auto& a = tri[i];
    const auto& b = tri[(i + 1) % tri.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
    perim += (b - a).norm();
  }
  const double inradius = tri.size() == 3 && perim > 0.0 ? std::abs(area2) / perim : 0.0;
  if (tri.size() == 3) report("end_state:support_polygon_empty", options_.com_margin - inradius, N / 2);
  return out;
}

StepResult SolveStep(const spot_kinematics::Model& model, const CentroidalChain& chain,
                     const StepSpec& spec, const WbcOptions& options, const WarmStart* warm,
                     std::shared_ptr<const StepProblem>* problem_out) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = spot_io::ThreadCpuMs();
  auto sp = std::make_shared<StepProblem>(model, chain, spec, options);
  if (problem_out != nullptr) *problem_out = sp;
  StepResult res;
  res.violated = sp->CheckEndStates();
  if (!res.violated.empty()) {
    std::sort(res.violated.begin(), res.violated.end(),
              [](const auto& a, const auto& b) { return a.violation > b.violation; });
    res.status = StepStatus::kInfeasible;
    res.ipopt_status = "not_run";
    res.x = sp->reference();
    res.solution = sp->Extract(res.x);
    res.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    res.cpu_ms = spot_io::ThreadCpuMs() - cpu0;
    return res;
  }
  auto& problem = std::const_pointer_cast<StepProblem>(sp)->problem();
  if (warm != nullptr && warm->problem && options.warm_start &&
      warm->problem->layout().knots == options.knots && warm->problem->spec().swing == spec.swing) {
    Eigen::VectorXd x0 = sp->ShiftedGuess(*warm->problem, warm->x);
    // Keep the fixed entries exact.
    Eigen::VectorXd lo(problem.NumVariables()), up(problem.NumVariables());
    problem.GetVariableBounds(lo.data(), up.data());
    for (int i = 0; i < x0.size(); ++i) {
      if (lo(i) == up(i)) x0(i) = lo(i);
    }
    problem.SetX(x0);
  }
  const SolveResult sr = SolveWithIpopt(problem, options.ipopt);
  res.ipopt_status = sr.ipopt_message;
  res.iterations = sr.iterations;
  res.solve_ms = sr.solve_ms;
  res.solve_cpu_ms = sr.solve_cpu_ms;
  res.hessian_cpu_ms = sr.hessian_cpu_ms;
  res.jacobian_cpu_ms = sr.jacobian_cpu_ms;
  res.function_cpu_ms = sr.function_cpu_ms;
  res.objective = sr.objective;
  res.constraint_violation = sr.constraint_violation;
  res.x = sr.x;
  res.solution = sp->Extract(sr.x);
  const double tol = std::max(options.ipopt.constr_viol_tol, 1e-9) * 10.0;
  if (sr.is_success() && sr.constraint_violation <= tol) {
    res.status = StepStatus::kSuccess;
  } else {
    res.status = sr.status == SolveStatus::kInfeasible ? StepStatus::kInfeasible : StepStatus::kNotConverged;
    for (const auto& g : problem.Violations(sr.x)) {
      if (g.violation > tol) res.violated.push_back(g);
    }
    std::sort(res.violated.begin(), res.violated.end(),
              [](const auto& a, const auto& b) { return a.violation > b.violation; });
  }
  res.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  res.cpu_ms = spot_io::ThreadCpuMs() - cpu0;
  return res;
}

}  // namespace spot_wbc

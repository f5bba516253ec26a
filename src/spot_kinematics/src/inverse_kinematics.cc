#include "spot_kinematics/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace spot_kinematics {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// (-pi, pi]; the arguments are sums of two angles, so the reduction is rarely needed.
double wrap(double a) {
  if (a > -kPi && a <= kPi) return a;
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// Angle of a sagittal (x, z) vector such that rotating about +y by t adds t to it.
inline double SagittalAngle(double x, double z) { return std::atan2(x, z); }

constexpr std::array<const char*, 3> kJointLabel = {"hip_x", "hip_y", "knee"};

}  // namespace

const char* ToString(IkStatus status) {
  switch (status) {
    case IkStatus::kSuccess: return "success";
    case IkStatus::kTooFar: return "target out of reach (beyond the stretched leg)";
    case IkStatus::kTooClose: return "target too close to the hip (inside the folded leg)";
    case IkStatus::kInsideHipOffset: return "target inside the hip_x offset cylinder";
    case IkStatus::kJointLimit: return "joint limit violated";
    case IkStatus::kNonFinite: return "target is not finite";
  }
  return "unknown";
}

std::string LegIkResult::message(const Model& model, Leg leg) const {
  std::ostringstream s;
  s << LegName(leg) << ": " << ToString(status);
  if (status == IkStatus::kJointLimit && joint >= 0) {
    s << ": " << model.joint_names[3 * LegIndex(leg) + joint] << " = " << q(joint)
      << (upper ? " > upper limit " : " < lower limit ") << limit;
  }
  return s.str();
}

Eigen::Vector3d LegForwardKinematics(const Model& model, Leg leg, const Eigen::Vector3d& q_leg) {
  const LegGeometry& g = model.leg(leg);
  const Eigen::Vector3d lower =
      g.knee_origin + Eigen::AngleAxisd(q_leg(2), Eigen::Vector3d::UnitY()) * g.foot_offset;
  const Eigen::Vector3d upper =
      g.hip_y_origin + Eigen::AngleAxisd(q_leg(1), Eigen::Vector3d::UnitY()) * lower;
  return g.hip_x_origin + Eigen::AngleAxisd(q_leg(0), Eigen::Vector3d::UnitX()) * upper;
}

LegIkResult LegInverseKinematics(const Model& model, Leg leg, const Eigen::Vector3d& foot_in_body,
                                 KneeBranch branch, double limit_tol) {
  LegIkResult res;
  if (!foot_in_body.allFinite()) {
    res.status = IkStatus::kNonFinite;
    return res;
  }
  const LegGeometry& g = model.leg(leg);
  // 1. hip_x: bring the target into the leg plane y_hip = L1.
  const Eigen::Vector3d p = foot_in_body - g.hip_x_origin;
  const double l1 = g.l1;
  const double r = std::hypot(p.y(), p.z());
  if (r < std::abs(l1) || r == 0.0) {
    res.status = IkStatus::kInsideHipOffset;
    return res;
  }
  const double phi = std::atan2(p.z(), p.y());
  const double q1 = wrap(phi + std::acos(l1 / r));
  const double hz = -std::sin(q1) * p.y() + std::cos(q1) * p.z();  // <= 0: foot below the hip
  // 2. knee: two-link chain in the sagittal plane of the hip frame, relative to hip_y.
  const double sx = p.x() - g.hip_y_origin.x();
  const double sz = hz - g.hip_y_origin.z();
  const double kx = g.knee_origin.x(), kz = g.knee_origin.z();
  const double fx = g.foot_offset.x(), fz = g.foot_offset.z();
  const double lk2 = g.l2 * g.l2, lf2 = g.l3 * g.l3;
  double d = (sx * sx + sz * sz - lk2 - lf2) / (2.0 * g.l2 * g.l3);
  constexpr double kSlack = 1e-12;  // round-off at the exact workspace boundary
  if (d > 1.0 + kSlack) {
    res.status = IkStatus::kTooFar;
    return res;
  }
  if (d < -1.0 - kSlack) {
    res.status = IkStatus::kTooClose;
    return res;
  }
  d = std::clamp(d, -1.0, 1.0);
  const double offset = g.knee_angle_offset;  // -delta for Spot
  const double bend = std::acos(d);
  const double q3 = wrap(branch == KneeBranch::kBackward ? offset - bend : offset + bend);
  // 3. hip_y: angle of the target minus angle of the two-link vector at q3.
  const double c3 = std::cos(q3), s3 = std::sin(q3);
  const double wx = kx + c3 * fx + s3 * fz;
  const double wz = kz - s3 * fx + c3 * fz;
  const double q2 = wrap(SagittalAngle(sx, sz) - SagittalAngle(wx, wz));
  res.q = Eigen::Vector3d(q1, q2, q3);
  const int base = 3 * LegIndex(leg);
  for (int k = 0; k < 3; ++k) {
    const double lo = model.q_lower(base + k), hi = model.q_upper(base + k);
    if (res.q(k) < lo - limit_tol || res.q(k) > hi + limit_tol) {
      res.status = IkStatus::kJointLimit;
      res.joint = k;
      res.upper = res.q(k) > hi + limit_tol;
      res.limit = res.upper ? hi : lo;
      return res;
    }
  }
  res.status = IkStatus::kSuccess;
  return res;
}

double LegWorkspaceMargin(const Model& model, Leg leg, const Eigen::Vector3d& foot_in_body,
                          KneeBranch branch, Eigen::Vector3d* q_out) {
  if (!foot_in_body.allFinite()) {
    if (q_out != nullptr) q_out->setZero();
    return -std::numeric_limits<double>::infinity();
  }
  const LegGeometry& g = model.leg(leg);
  const Eigen::Vector3d p = foot_in_body - g.hip_x_origin;
  const double l1 = g.l1;
  const double r = std::hypot(p.y(), p.z());
  // Inside the hip_x offset cylinder: the relative depth, and the tangent solution (acos(+-1)).
  const double hip_excess = r > 0.0 ? std::max(0.0, (std::abs(l1) - r) / std::abs(l1)) : 1.0;
  const double ratio = r > 0.0 ? std::clamp(l1 / r, -1.0, 1.0) : 1.0;
  const double q1 = wrap(std::atan2(p.z(), p.y()) + std::acos(ratio));
  const double hz = -std::sin(q1) * p.y() + std::cos(q1) * p.z();
  const double sx = p.x() - g.hip_y_origin.x();
  const double sz = hz - g.hip_y_origin.z();
  const double kx = g.knee_origin.x(), kz = g.knee_origin.z();
  const double fx = g.foot_offset.x(), fz = g.foot_offset.z();
  const double lk2 = g.l2 * g.l2, lf2 = g.l3 * g.l3;
  const double d = (sx * sx + sz * sz - lk2 - lf2) / (2.0 * g.l2 * g.l3);
  const double reach_excess = std::max(0.0, std::abs(d) - 1.0);
  const double offset = g.knee_angle_offset;
  const double bend = std::acos(std::clamp(d, -1.0, 1.0));
  const double q3 = wrap(branch == KneeBranch::kBackward ? offset - bend : offset + bend);
  const double c3 = std::cos(q3), s3 = std::sin(q3);
  const double wx = kx + c3 * fx + s3 * fz;
  const double wz = kz - s3 * fx + c3 * fz;
  const double q2 = wrap(SagittalAngle(sx, sz) - SagittalAngle(wx, wz));
  const Eigen::Vector3d q(q1, q2, q3);
  if (q_out != nullptr) *q_out = q;
  const int base = 3 * LegIndex(leg);
  double margin = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    margin = std::min({margin, q(k) - model.q_lower(base + k), model.q_upper(base + k) - q(k)});
  }
  // Outside the geometric workspace the angles are those of the nearest boundary solution;
  // subtracting the excess keeps the margin negative there even if those angles are in limits.
  if (hip_excess > 0.0 || reach_excess > 0.0) {
    margin = std::min(margin, 0.0) - hip_excess - reach_excess;
  }
  return margin;
}

std::string IkResult::message(const Model& model) const {
  if (is_success() || !failed_leg) return ToString(status);
  return legs[LegIndex(*failed_leg)].message(model, *failed_leg);
}

IkResult InverseKinematics(const Model& model, const Eigen::Isometry3d& base,
                           const std::array<Eigen::Vector3d, kNumLegs>& feet_world,
                           KneeBranch branch) {
  IkResult out;
  out.status = IkStatus::kSuccess;
  const Eigen::Isometry3d inv = base.inverse();
  for (Leg leg : kAllLegs) {
    const int l = LegIndex(leg);
    out.legs[l] = LegInverseKinematics(model, leg, inv * feet_world[l], branch);
    if (out.legs[l].is_success()) {
      out.q.segment<3>(3 * l) = out.legs[l].q;
    } else if (!out.failed_leg) {
      out.failed_leg = leg;
      out.status = out.legs[l].status;
    }
  }
  if (!out.is_success()) out.q.setZero();
  return out;
}

}  // namespace spot_kinematics

#include "spot_wbc/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "spot_io/file.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/kinematics.h"
#include "spot_wbc/rotation.h"

namespace spot_wbc {
namespace {

using Vector18 = Eigen::Matrix<double, 18, 1>;

/// (p, phi relative to heading, joints) of a knot.
Vector18 coords(const KnotState& k, const Eigen::Matrix3d& heading) {
  Vector18 y;
  y.head<3>() = k.position;
  y.segment<3>(3) = RotationLog(heading.transpose() * k.orientation.toRotationMatrix());
  y.tail<12>() = k.joints;
  return y;
}

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

template <class V>
std::string arr(const V& v) {
  std::string s = "[";
  for (int i = 0; i < static_cast<int>(v.size()); ++i) {
    if (i) s += ", ";
    s += num(v(i));
  }
  return s + "]";
}

std::string QVector(const Eigen::Vector3d& p, const Eigen::Quaterniond& o,
                    const spot_kinematics::Vector12d& j) {
  Eigen::Matrix<double, 19, 1> q;
  q << p, o.w(), o.x(), o.y(), o.z(), j;
  return arr(q);
}

std::string quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}

}  // namespace

bool GaitPlanResult::all_success() const { return failures() == 0; }

int GaitPlanResult::failures() const {
  int n = 0;
  for (const auto& s : steps) n += s.is_success() ? 0 : 1;
  return n;
}

double GaitPlanResult::duration() const {
  return steps.empty() ? 0.0 : step_start.back() + steps.back().solution.duration();
}

GaitPlanResult PlanGaitTrajectory(const spot_kinematics::Model& model,
                                  const std::vector<StepSpec>& steps, const WbcOptions& options,
                                  const StepCallback& callback) {
  const CentroidalChain chain(model);
  GaitPlanResult out;
  out.specs = steps;
  std::map<int, WarmStart> warm;  // last successful step per swing leg
  double t = 0.0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const int leg = spot_kinematics::LegIndex(steps[k].swing);
    const auto it = warm.find(leg);
    std::shared_ptr<const StepProblem> built;
    StepResult r = SolveStep(model, chain, steps[k], options,
                             it != warm.end() ? &it->second : nullptr, &built);
    if (r.is_success()) warm[leg] = WarmStart{built, r.x};
    out.step_start.push_back(t);
    t += r.solution.duration();
    out.steps.push_back(std::move(r));
    if (callback) callback(static_cast<int>(k), static_cast<int>(steps.size()), out.steps.back());
  }
  return out;
}

Eigen::Matrix3d LeftJacobian(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d k = skew<double>(phi);
  double a, b;
  if (t2 < 1e-8) {
    a = 0.5 - t2 / 24.0;
    b = 1.0 / 6.0 - t2 / 120.0;
  } else {
    const double t = std::sqrt(t2);
    a = (1.0 - std::cos(t)) / t2;
    b = (t - std::sin(t)) / (t2 * t);
  }
  return Eigen::Matrix3d::Identity() + a * k + b * k * k;
}

namespace {

/// Per step: knot times (global), coordinates (p, phi relative to the heading, joints) and the
/// Hermite slopes (central differences, across step junctions too; zero at the very ends).
struct Spline {
  Eigen::Matrix3d heading;
  std::vector<double> t;
  std::vector<Vector18> y, m;
};

std::vector<Spline> BuildSplines(const GaitPlanResult& plan) {
  const std::size_t S = plan.steps.size();
  std::vector<Spline> sp(S);
  for (std::size_t k = 0; k < S; ++k) {
    const StepSolution& s = plan.steps[k].solution;
    sp[k].heading = YawRotation(s.heading);
    for (const KnotState& kn : s.knots) {
      sp[k].t.push_back(plan.step_start[k] + kn.t);
      sp[k].y.push_back(coords(kn, sp[k].heading));
    }
  }
  for (std::size_t k = 0; k < S; ++k) {
    Spline& c = sp[k];
    const std::size_t N = c.y.size();
    c.m.assign(N, Vector18::Zero());
    for (std::size_t n = 1; n + 1 < N; ++n) c.m[n] = (c.y[n + 1] - c.y[n - 1]) / (c.t[n + 1] - c.t[n - 1]);
    if (k > 0) {
      const StepSolution& prev = plan.steps[k - 1].solution;
      const KnotState& kp = prev.knots[prev.knots.size() - 2];
      const double tp = plan.step_start[k - 1] + kp.t;
      c.m[0] = (c.y[1] - coords(kp, c.heading)) / (c.t[1] - tp);
    }
    if (k + 1 < S) {
      const KnotState& kn = plan.steps[k + 1].solution.knots[1];
      const double tn = plan.step_start[k + 1] + kn.t;
      c.m[N - 1] = (coords(kn, c.heading) - c.y[N - 2]) / (tn - c.t[N - 2]);
    }
  }
  return sp;
}

/// Cubic Hermite basis at s in [0, 1] over an interval of length dt: value and derivative
/// weights for (y0, m0, y1, m1).
struct Hermite {
  double h00, h10, h01, h11, d00, d10, d01, d11;
  Hermite(double s, double dt) {
    const double s2 = s * s, s3 = s2 * s;
    h00 = 2 * s3 - 3 * s2 + 1;
    h10 = (s3 - 2 * s2 + s) * dt;
    h01 = -2 * s3 + 3 * s2;
    h11 = (s3 - s2) * dt;
    d00 = (6 * s2 - 6 * s) / dt;
    d10 = 3 * s2 - 4 * s + 1;
    d01 = (-6 * s2 + 6 * s) / dt;
    d11 = 3 * s2 - 2 * s;
  }
};

/// Walks the samples through the steps and knot intervals: for sample time t, the step k (the
/// last one starting at or before t) and the interval n of its knots containing t.
struct Cursor {
  std::size_t k = 0, n = 0;
  void advance(const std::vector<Spline>& sp, double t) {
    while (k + 1 < sp.size() && t >= sp[k + 1].t.front()) {
      ++k;
      n = 0;
    }
    const Spline& c = sp[k];
    while (n + 2 < c.t.size() && t >= c.t[n + 1]) ++n;
  }
};

std::size_t SampleCount(const GaitPlanResult& plan, double rate_hz) {
  return static_cast<std::size_t>(std::floor(plan.duration() * rate_hz + 1e-9)) + 1;
}

}  // namespace

std::vector<DenseSample> ResampleTrajectory(const GaitPlanResult& plan, double rate_hz) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("ResampleTrajectory: rate must be > 0");
  if (plan.steps.empty()) throw std::invalid_argument("ResampleTrajectory: empty plan");
  const std::vector<Spline> sp = BuildSplines(plan);
  const std::size_t count = SampleCount(plan, rate_hz);
  std::vector<DenseSample> out;
  out.reserve(count);
  Cursor cur;
  for (std::size_t j = 0; j < count; ++j) {
    const double t = static_cast<double>(j) / rate_hz;
    cur.advance(sp, t);
    const Spline& c = sp[cur.k];
    const std::size_t n = cur.n;
    const double dt = c.t[n + 1] - c.t[n];
    const Hermite b(std::clamp((t - c.t[n]) / dt, 0.0, 1.0), dt);
    const Vector18 y = b.h00 * c.y[n] + b.h10 * c.m[n] + b.h01 * c.y[n + 1] + b.h11 * c.m[n + 1];
    const Vector18 yd = b.d00 * c.y[n] + b.d10 * c.m[n] + b.d01 * c.y[n + 1] + b.d11 * c.m[n + 1];
    DenseSample d;
    d.t = t;
    d.position = y.head<3>();
    const Eigen::Vector3d phi = y.segment<3>(3);
    d.orientation = Eigen::Quaterniond(c.heading * RotationExp<double>(phi)).normalized();
    d.joints = y.tail<12>();
    d.v.head<3>() = yd.head<3>();
    d.v.segment<3>(3) = c.heading * LeftJacobian(phi) * yd.segment<3>(3);
    d.v.tail<12>() = yd.tail<12>();
    out.push_back(d);
  }
  return out;
}

std::vector<DenseSample> DenseReference(const spot_kinematics::Model& model,
                                        const GaitPlanResult& plan, double rate_hz) {
  if (!(rate_hz > 0.0)) throw std::invalid_argument("DenseReference: rate must be > 0");
  if (plan.steps.empty()) throw std::invalid_argument("DenseReference: empty plan");
  if (plan.specs.size() != plan.steps.size() || plan.step_start.size() != plan.steps.size()) {
    throw std::invalid_argument("DenseReference: specs, steps and step_start sizes differ");
  }
  const std::vector<Spline> sp = BuildSplines(plan);
  spot_kinematics::Data data(model);
  // Swing-foot knot positions (sphere centres by FK of the knots) per step and leg.
  std::vector<std::vector<std::array<Eigen::Vector3d, kNumLegs>>> foot(plan.steps.size());
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    for (const KnotState& kn : plan.steps[k].solution.knots) {
      Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
      base.translation() = kn.position;
      base.linear() = kn.orientation.normalized().toRotationMatrix();
      foot[k].push_back(spot_kinematics::FootPositions(model, data, base, kn.joints));
    }
  }
  const std::size_t count = SampleCount(plan, rate_hz);
  std::vector<DenseSample> out;
  out.reserve(count);
  std::vector<Eigen::Isometry3d> bases;
  bases.reserve(count);
  Cursor cur;
  for (std::size_t j = 0; j < count; ++j) {
    const double t = static_cast<double>(j) / rate_hz;
    cur.advance(sp, t);
    const std::size_t k = cur.k, n = cur.n;
    const Spline& c = sp[k];
    const std::vector<KnotState>& knots = plan.steps[k].solution.knots;
    const StepSpec& spec = plan.specs[k];
    const double dt = c.t[n + 1] - c.t[n];
    const double tau = std::clamp(t - c.t[n], 0.0, dt);
    const Hermite b(tau / dt, dt);
    const Vector18 y = b.h00 * c.y[n] + b.h10 * c.m[n] + b.h01 * c.y[n + 1] + b.h11 * c.m[n + 1];
    DenseSample d;
    d.t = t;
    // CoM: the exact integral of the linear acceleration between knots n and n+1.
    const KnotState& a = knots[n];
    const KnotState& e = knots[n + 1];
    const Eigen::Vector3d jerk = (e.com_acceleration - a.com_acceleration) / dt;
    d.com = a.com + tau * a.com_velocity + 0.5 * tau * tau * a.com_acceleration + tau * tau * tau / 6.0 * jerk;
    d.com_velocity = a.com_velocity + tau * a.com_acceleration + 0.5 * tau * tau * jerk;
    d.com_acceleration = a.com_acceleration + tau * jerk;
    const Eigen::Matrix3d R = c.heading * RotationExp<double>(Eigen::Vector3d(y.segment<3>(3)));
    d.orientation = Eigen::Quaterniond(R).normalized();
    // Foot targets (sphere centres).
    std::array<Eigen::Vector3d, kNumLegs> target;
    const int sw = spot_kinematics::LegIndex(spec.swing);
    for (int l = 0; l < kNumLegs; ++l) {
      const auto L = static_cast<std::size_t>(l);
      if (a.contact[L] && e.contact[L]) {
        // On the foothold over the whole interval: the start stance's, or the end stance's
        // for the swing foot once it has landed.
        const bool landed = l == sw && n + 1 > knots.size() / 2;
        target[L] = spot_kinematics::FootTargetFromContact(model, landed ? spec.end.feet[L] : spec.start.feet[L]);
        continue;
      }
      // In the air: Hermite through the knot positions, zero slope where it leaves or reaches
      // its foothold, central differences elsewhere.
      const auto& P = foot[k];
      auto slope = [&](std::size_t i) -> Eigen::Vector3d {
        if (knots[i].contact[L] || i == 0 || i + 1 >= knots.size()) return Eigen::Vector3d::Zero();
        return (P[i + 1][L] - P[i - 1][L]) / (c.t[i + 1] - c.t[i - 1]);
      };
      target[L] = b.h00 * P[n][L] + b.h10 * slope(n) + b.h01 * P[n + 1][L] + b.h11 * slope(n + 1);
    }
    // Base and joints: CoM(base, joints) = d.com with every foot on its target.
    spot_kinematics::Vector12d q = y.tail<12>();
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = R;
    base.translation() = y.head<3>();
    for (int it = 0; it < 20; ++it) {
      const Eigen::Vector3d com = spot_kinematics::CenterOfMass(model, data, base, q);
      const Eigen::Vector3d shift = d.com - com;
      base.translation() += shift;  // the CoM moves with the base one to one
      const Eigen::Isometry3d inv = base.inverse();
      for (int l = 0; l < kNumLegs; ++l) {
        const auto ik = spot_kinematics::LegInverseKinematics(
            model, static_cast<Leg>(l), inv * target[static_cast<std::size_t>(l)],
            spot_kinematics::KneeBranch::kBackward, 1e-9);
        if (ik.is_success()) q.segment<3>(3 * l) = ik.q;
      }
      if (shift.norm() < 1e-10) break;
    }
    d.position = base.translation();
    d.joints = q;
    bases.push_back(base);
    out.push_back(d);
  }
  // Velocities by central differences of the samples (one-sided at the ends).
  const double delta = 1.0 / rate_hz;
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t j0 = j == 0 ? 0 : j - 1, j1 = j + 1 < count ? j + 1 : j;
    if (j0 == j1) continue;
    const double span = static_cast<double>(j1 - j0) * delta;
    DenseSample& d = out[j];
    d.v.head<3>() = (bases[j1].translation() - bases[j0].translation()) / span;
    d.v.segment<3>(3) = RotationLog(Eigen::Matrix3d(bases[j1].linear() * bases[j0].linear().transpose())) / span;
    d.v.tail<12>() = (out[j1].joints - out[j0].joints) / span;
  }
  return out;
}

std::string TrajectoryToJson(const spot_kinematics::Model& model, const GaitPlanResult& plan,
                             const WbcOptions& o, const std::vector<DenseSample>& dense,
                             double rate_hz) {
  std::ostringstream os;
  os << "{\n\"format\": \"spot_wbc_trajectory\", \"version\": 1,\n";
  os << "\"status\": " << quote(plan.all_success() ? "ok" : "failed") << ",\n";
  os << "\"joint_names\": [";
  for (std::size_t i = 0; i < model.joint_names.size(); ++i) os << (i ? ", " : "") << quote(model.joint_names[i]);
  os << "],\n";
  os << "\"options\": {\"knots\": " << o.knots << ", \"duration\": " << num(o.duration)
     << ", \"mu\": " << num(o.mu) << ", \"com_margin\": " << num(o.com_margin)
     << ", \"orientation_bound\": " << num(o.orientation_bound)
     << ", \"exact_hessian\": " << (o.ipopt.exact_hessian ? "true" : "false") << "},\n";
  os << "\"duration\": " << num(plan.duration()) << ",\n\"steps\": [\n";
  for (std::size_t k = 0; k < plan.steps.size(); ++k) {
    const StepResult& r = plan.steps[k];
    os << "{\"index\": " << k << ", \"swing\": " << quote(std::string(spot_kinematics::LegName(plan.specs[k].swing)))
       << ", \"status\": " << quote(ToString(r.status)) << ", \"ipopt_status\": " << quote(r.ipopt_status)
       << ", \"iterations\": " << r.iterations << ", \"solve_ms\": " << num(r.solve_ms)
       << ", \"constraint_violation\": " << num(r.constraint_violation)
       << ", \"objective\": " << num(r.objective) << ", \"t_start\": " << num(plan.step_start[k])
       << ", \"heading\": " << num(r.solution.heading) << ",\n \"violated\": [";
    for (std::size_t i = 0; i < r.violated.size(); ++i) {
      os << (i ? ", " : "") << "{\"group\": " << quote(r.violated[i].group)
         << ", \"violation\": " << num(r.violated[i].violation) << ", \"row\": " << r.violated[i].row << "}";
    }
    os << "],\n \"knots\": [\n";
    for (std::size_t n = 0; n < r.solution.knots.size(); ++n) {
      const KnotState& kn = r.solution.knots[n];
      os << "  {\"t\": " << num(plan.step_start[k] + kn.t) << ", \"q\": " << QVector(kn.position, kn.orientation, kn.joints)
         << ", \"v\": " << arr(kn.v) << ", \"forces\": {";
      for (int l = 0; l < kNumLegs; ++l) {
        os << (l ? ", " : "") << quote(std::string(spot_kinematics::LegName(static_cast<Leg>(l)))) << ": "
           << arr(kn.force[static_cast<std::size_t>(l)]);
      }
      os << "}, \"contact\": [";
      for (int l = 0; l < kNumLegs; ++l) os << (l ? ", " : "") << (kn.contact[static_cast<std::size_t>(l)] ? "true" : "false");
      os << "], \"com\": " << arr(kn.com) << ", \"com_velocity\": " << arr(kn.com_velocity)
         << ", \"angular_momentum\": " << arr(kn.angular_momentum) << "}"
         << (n + 1 < r.solution.knots.size() ? ",\n" : "\n");
    }
    os << " ]}" << (k + 1 < plan.steps.size() ? ",\n" : "\n");
  }
  os << "],\n\"dense\": {\"rate_hz\": " << num(rate_hz) << ", \"count\": " << dense.size()
     << ", \"t0\": 0,\n \"q\": [\n";
  for (std::size_t j = 0; j < dense.size(); ++j) {
    os << "  " << QVector(dense[j].position, dense[j].orientation, dense[j].joints) << (j + 1 < dense.size() ? ",\n" : "\n");
  }
  os << " ],\n \"v\": [\n";
  for (std::size_t j = 0; j < dense.size(); ++j) {
    os << "  " << arr(dense[j].v) << (j + 1 < dense.size() ? ",\n" : "\n");
  }
  os << " ]}\n}\n";
  return os.str();
}

}  // namespace spot_wbc

// Constructors of the constraint sets: which variables each element reads, and its bounds.
// (The key functions here keep the AutoDiff instantiations in this one translation unit.)
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "spot_wbc/constraints/contact_constraints.h"
#include "spot_wbc/constraints/dynamics_constraints.h"
#include "spot_wbc/constraints/kinematic_constraints.h"
#include "infinity.h"

namespace spot_wbc {
namespace {

using internal::kInf;

std::vector<int> range(int first, int count) {
  std::vector<int> v(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) v[static_cast<std::size_t>(i)] = first + i;
  return v;
}

void append(std::vector<int>& a, const std::vector<int>& b) { a.insert(a.end(), b.begin(), b.end()); }

std::vector<double> zeros(int n) { return std::vector<double>(static_cast<std::size_t>(n), 0.0); }

}  // namespace

// --- kinematic ----------------------------------------------------------------------------------

VelocityConstraint::VelocityConstraint(const StepLayout& L, const Eigen::Matrix3d& heading)
    : ElementConstraintSet("velocity"), heading_(heading) {
  for (int n = 0; n + 1 < L.knots; ++n) {
    nlp::Element pos;
    pos.vars = range(L.p(n, 0), 3);
    append(pos.vars, range(L.p(n + 1, 0), 3));
    append(pos.vars, range(L.v(n, 0), 3));
    pos.vars.push_back(L.h(n));
    pos.nonlinear = {9};  // affine in the rest once h is fixed
    pos.knot = n;
    pos.kind = 0;
    AddElement(pos, zeros(3), zeros(3));
    nlp::Element rot;
    rot.vars = range(L.phi(n, 0), 3);
    append(rot.vars, range(L.phi(n + 1, 0), 3));
    append(rot.vars, range(L.v(n, 3), 3));
    rot.vars.push_back(L.h(n));
    rot.nonlinear = range(0, 10);
    rot.knot = n;
    rot.kind = 2;
    AddElement(rot, zeros(3), zeros(3));
    for (int j = 0; j < 12; ++j) {
      nlp::Element jt;
      jt.vars = {L.joint(n, j), L.joint(n + 1, j), L.v(n, 6 + j), L.h(n)};
      jt.nonlinear = {3};
      jt.knot = n;
      jt.kind = 1;
      AddElement(jt, zeros(1), zeros(1));
    }
  }
}
VelocityConstraint::~VelocityConstraint() = default;

OrientationConstraint::OrientationConstraint(const StepLayout& L, const std::vector<int>& knots,
                                             double bound)
    : ElementConstraintSet("orientation") {
  for (int n : knots) {
    nlp::Element e;
    e.vars = range(L.phi(n, 0), 3);
    e.nonlinear = {0, 1, 2};
    e.knot = n;
    AddElement(e, {-kInf}, {bound * bound});
  }
}
OrientationConstraint::~OrientationConstraint() = default;

ComKinematicsConstraint::ComKinematicsConstraint(const StepLayout& L, const CentroidalChain& chain,
                                                 const Eigen::Matrix3d& heading,
                                                 const std::vector<bool>& q_fixed)
    : ElementConstraintSet("com_kinematics"), chain_(chain), heading_(heading) {
  for (int n = 0; n < L.knots; ++n) {
    nlp::Element e;
    e.vars = range(L.q(n, 0), 18);
    append(e.vars, range(L.r(n, 0), 3));
    e.nonlinear = range(3, 15);  // phi and joints; affine in p and r
    // With q fixed the function is affine in the free variables (r): no Hessian entries.
    if (q_fixed[static_cast<std::size_t>(n)]) e.nonlinear.clear();
    e.knot = n;
    AddElement(e, zeros(3), zeros(3));
  }
}
ComKinematicsConstraint::~ComKinematicsConstraint() = default;

namespace {

/// Position of each element-local variable in e.nonlinear (-1 if linear).
void NonlinearPositions(const nlp::Element& e, int* pos) {
  for (std::size_t i = 0; i < e.vars.size(); ++i) pos[i] = -1;
  for (std::size_t c = 0; c < e.nonlinear.size(); ++c) pos[e.nonlinear[c]] = static_cast<int>(c);
}

void ClearColumns(const nlp::Element& e, double (&columns)[kMaxElementVars][kMaxElementVars]) {
  for (std::size_t c = 0; c < e.nonlinear.size(); ++c) {
    for (std::size_t i = 0; i < e.vars.size(); ++i) columns[c][i] = 0.0;
  }
}

}  // namespace

void ComKinematicsConstraint::CustomElementHessian(const nlp::Element& e, const double* x,
                                                   const double* lambda,
                                                   HessianColumns& columns) const {
  // [p (3), phi (3), joints (12), r (3)]: lambda^T g = lambda^T (r - p) - lambda^T S / M with
  // S = sum_l S_l(phi, q_l): the Hessian is the sum of the legs' 6 x 6 blocks.
  using T = FixedAd2<6, 6>;
  int pos[kMaxElementVars];
  NonlinearPositions(e, pos);
  ClearColumns(e, columns);
  const int all[6] = {0, 1, 2, 3, 4, 5};
  for (int leg = 0; leg < spot_kinematics::kNumLegs; ++leg) {
    const int local[6] = {3, 4, 5, 6 + 3 * leg, 7 + 3 * leg, 8 + 3 * leg};
    double y[6];
    for (int i = 0; i < 6; ++i) y[i] = x[local[i]];
    T ya[6];
    SeedSecondOrder<6, 6>(y, 6, all, 6, ya);
    const Vec3<T> sl = chain_.LegMassMoment<T>(leg, heading_, ya, ya + 3);
    for (int a = 0; a < 6; ++a) {
      const int c = pos[local[a]];
      if (c < 0) continue;
      for (int b = 0; b < 6; ++b) {
        double v = 0.0;
        for (int k = 0; k < 3; ++k) v += lambda[k] * sl(k).derivatives()(a).derivatives()(b);
        columns[c][local[b]] -= v / chain_.total_mass;
      }
    }
  }
}

void CentroidalMomentumConstraint::CustomElementHessian(const nlp::Element& e, const double* x,
                                                        const double* lambda,
                                                        HessianColumns& columns) const {
  // [phi (3), joints (12), v (18), H (3)]: lambda^T g = lambda^T H - lambda^T h_G / M with
  // h_G = sum_l K_l - S x P / M (CentroidalChain::LegMomentum), so
  //   Hess = sum_l Hess(-lambda^T K_l / M + wS^T S_l + wP^T P_l)
  //          + (J_S^T B J_P + J_P^T B^T J_S) / M^2,
  // lambda^T (S x P) = S^T B P, B = -[lambda]x, wS = B P / M^2 = (P x lambda) / M^2,
  // wP = B^T S / M^2 = (lambda x S) / M^2 (S, P the totals at x).
  using T = FixedAd2<12, 6>;
  constexpr int kN = 36;
  const double M = chain_.total_mass;
  int pos[kMaxElementVars];
  NonlinearPositions(e, pos);
  ClearColumns(e, columns);
  const int nonlinear6[6] = {0, 1, 2, 3, 4, 5};
  // Per leg: S_l, P_l, K_l with first and second derivatives over the leg's 12 variables
  // y = [phi (3), q_l (3), omega (3), qdot_l (3)].
  std::array<std::array<int, 12>, spot_kinematics::kNumLegs> local{};
  std::array<std::array<Vec3<T>, 3>, spot_kinematics::kNumLegs> terms;  // S, P, K
  Eigen::Vector3d S = Eigen::Vector3d::Zero(), P = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, kN> JS = Eigen::Matrix<double, 3, kN>::Zero();
  Eigen::Matrix<double, 3, kN> JP = Eigen::Matrix<double, 3, kN>::Zero();
  for (int leg = 0; leg < spot_kinematics::kNumLegs; ++leg) {
    auto& loc = local[static_cast<std::size_t>(leg)];
    for (int i = 0; i < 3; ++i) {
      loc[static_cast<std::size_t>(i)] = i;                      // phi
      loc[static_cast<std::size_t>(3 + i)] = 3 + 3 * leg + i;    // q_l
      loc[static_cast<std::size_t>(6 + i)] = 18 + i;             // omega
      loc[static_cast<std::size_t>(9 + i)] = 21 + 3 * leg + i;   // qdot_l
    }
    double y[12];
    for (int i = 0; i < 12; ++i) y[i] = x[loc[static_cast<std::size_t>(i)]];
    T ya[12];
    SeedSecondOrder<12, 6>(y, 12, nonlinear6, 6, ya);
    auto& t = terms[static_cast<std::size_t>(leg)];
    chain_.LegMomentum<T>(leg, heading_, ya, ya + 3, ya + 6, ya + 9, t[0], t[1], t[2]);
    for (int k = 0; k < 3; ++k) {
      S(k) += t[0](k).value().value();
      P(k) += t[1](k).value().value();
      for (int b = 0; b < 12; ++b) {
        JS(k, loc[static_cast<std::size_t>(b)]) += t[0](k).value().derivatives()(b);
        JP(k, loc[static_cast<std::size_t>(b)]) += t[1](k).value().derivatives()(b);
      }
    }
  }
  const Eigen::Vector3d lam(lambda[0], lambda[1], lambda[2]);
  const Eigen::Vector3d wS = P.cross(lam) / (M * M), wP = lam.cross(S) / (M * M);
  const Eigen::Vector3d wK = -lam / M;
  for (int leg = 0; leg < spot_kinematics::kNumLegs; ++leg) {
    const auto& loc = local[static_cast<std::size_t>(leg)];
    const auto& t = terms[static_cast<std::size_t>(leg)];
    for (int a = 0; a < 6; ++a) {
      const int c = pos[loc[static_cast<std::size_t>(a)]];
      if (c < 0) continue;
      for (int b = 0; b < 12; ++b) {
        double v = 0.0;
        for (int k = 0; k < 3; ++k) {
          v += wS(k) * t[0](k).derivatives()(a).derivatives()(b) +
               wP(k) * t[1](k).derivatives()(a).derivatives()(b) +
               wK(k) * t[2](k).derivatives()(a).derivatives()(b);
        }
        columns[c][loc[static_cast<std::size_t>(b)]] += v;
      }
    }
  }
  // Coupling: (C + C^T) / M^2 with C = J_S^T B J_P.
  Eigen::Matrix3d B;
  B << 0.0, lam.z(), -lam.y(), -lam.z(), 0.0, lam.x(), lam.y(), -lam.x(), 0.0;  // -[lambda]x
  const Eigen::Matrix<double, 3, kN> BJP = B * JP;
  const Eigen::Matrix<double, 3, kN> BtJS = B.transpose() * JS;
  for (std::size_t cc = 0; cc < e.nonlinear.size(); ++cc) {
    const int j = e.nonlinear[cc];
    for (int i = 0; i < kN; ++i) {
      // C(i, j) + C(j, i) = J_S(:, i) . (B J_P)(:, j) + J_P(:, i) . (B^T J_S)(:, j)
      columns[cc][i] += (JS.col(i).dot(BJP.col(j)) + JP.col(i).dot(BtJS.col(j))) / (M * M);
    }
  }
}

CentroidalMomentumConstraint::CentroidalMomentumConstraint(const StepLayout& L,
                                                           const CentroidalChain& chain,
                                                           const Eigen::Matrix3d& heading,
                                                           const std::vector<bool>& q_fixed)
    : ElementConstraintSet("centroidal_momentum"), chain_(chain), heading_(heading) {
  for (int n = 0; n < L.knots; ++n) {
    nlp::Element e;
    e.vars = range(L.phi(n, 0), 15);  // phi (3) and joints (12) are contiguous
    append(e.vars, range(L.v(n, 0), 18));
    append(e.vars, range(L.H(n, 0), 3));
    e.nonlinear = range(0, 15);  // linear in v and H once the configuration is fixed
    if (q_fixed[static_cast<std::size_t>(n)]) e.nonlinear.clear();
    e.knot = n;
    AddElement(e, zeros(3), zeros(3));
  }
}
CentroidalMomentumConstraint::~CentroidalMomentumConstraint() = default;

namespace {
nlp::Element FootElement(const StepLayout& L, const FootTarget& t, int index) {
  nlp::Element e;
  e.vars = range(L.p(t.knot, 0), 6);               // p, phi
  append(e.vars, range(L.joint(t.knot, 3 * t.leg), 3));  // the leg's joints
  e.nonlinear = range(3, 6);
  e.knot = t.knot;
  e.leg = t.leg;
  e.kind = index;
  return e;
}
}  // namespace

StanceFootConstraint::StanceFootConstraint(const StepLayout& L, const CentroidalChain& chain,
                                           const Eigen::Matrix3d& heading,
                                           const std::vector<FootTarget>& targets)
    : ElementConstraintSet("stance_feet"), chain_(chain), heading_(heading), targets_(targets) {
  for (std::size_t i = 0; i < targets_.size(); ++i) {
    AddElement(FootElement(L, targets_[i], static_cast<int>(i)), zeros(3), zeros(3));
  }
}
StanceFootConstraint::~StanceFootConstraint() = default;

SwingClearanceConstraint::SwingClearanceConstraint(const StepLayout& L, const CentroidalChain& chain,
                                                   const Eigen::Matrix3d& heading,
                                                   const std::vector<FootTarget>& targets)
    : ElementConstraintSet("swing_clearance"), chain_(chain), heading_(heading) {
  for (std::size_t i = 0; i < targets.size(); ++i) {
    AddElement(FootElement(L, targets[i], static_cast<int>(i)), {targets[i].min_sole_z}, {kInf});
  }
}
SwingClearanceConstraint::~SwingClearanceConstraint() = default;

JointTorqueConstraint::JointTorqueConstraint(const StepLayout& L, const CentroidalChain& chain,
                                             const Eigen::Matrix3d& heading,
                                             const std::vector<TorqueTarget>& targets,
                                             const Eigen::Matrix<double, 12, 1>& effort,
                                             double ratio, double gravity)
    : ElementConstraintSet("joint_torque"), chain_(chain), heading_(heading), gravity_(gravity) {
  if (!(ratio > 0.0) || !(effort.array() > 0.0).all()) {
    throw std::invalid_argument("joint_torque: ratio and effort limits must be > 0");
  }
  inv_effort_ = effort.cwiseInverse();
  for (const TorqueTarget& t : targets) {
    nlp::Element e;
    e.vars = range(L.phi(t.knot, 0), 3);
    append(e.vars, range(L.joint(t.knot, 3 * t.leg), 3));
    append(e.vars, range(L.f(t.knot, t.leg, 0), 3));
    if (!t.q_fixed) e.nonlinear = range(0, 6);  // affine in f once (phi, q) are fixed
    e.knot = t.knot;
    e.leg = t.leg;
    AddElement(e, std::vector<double>(3, -ratio), std::vector<double>(3, ratio));
  }
}
JointTorqueConstraint::~JointTorqueConstraint() = default;

// --- contact ------------------------------------------------------------------------------------

FrictionConeConstraint::FrictionConeConstraint(const StepLayout& L, const ContactSchedule& contact,
                                               double mu)
    : ElementConstraintSet("friction"), mu_(mu) {
  for (int n = 0; n < L.knots; ++n) {
    for (int leg = 0; leg < 4; ++leg) {
      if (!contact[static_cast<std::size_t>(n)][static_cast<std::size_t>(leg)]) continue;
      nlp::Element e;
      e.vars = range(L.f(n, leg, 0), 3);
      e.knot = n;
      e.leg = leg;
      AddElement(e, std::vector<double>(4, -kInf), zeros(4));
    }
  }
}
FrictionConeConstraint::~FrictionConeConstraint() = default;

SupportPolygonConstraint::SupportPolygonConstraint(
    const StepLayout& L, const std::vector<std::vector<Eigen::Vector2d>>& polygons, double margin)
    : ElementConstraintSet("support_polygon"), polygons_(polygons) {
  if (static_cast<int>(polygons_.size()) != L.knots) {
    throw std::invalid_argument("support_polygon: expected one polygon per knot");
  }
  for (int n = 0; n < L.knots; ++n) {
    const auto& poly = polygons_[static_cast<std::size_t>(n)];
    if (poly.size() < 3) throw std::invalid_argument("support_polygon: degenerate polygon");
    nlp::Element e;
    e.vars = {L.r(n, 0), L.r(n, 1)};
    e.knot = n;
    AddElement(e, std::vector<double>(poly.size(), margin), std::vector<double>(poly.size(), kInf));
  }
}
SupportPolygonConstraint::~SupportPolygonConstraint() = default;

TotalTimeConstraint::TotalTimeConstraint(const StepLayout& L, double lo, double hi)
    : ElementConstraintSet("total_time") {
  nlp::Element e;
  e.vars = range(L.h(0), L.knots - 1);
  AddElement(e, {lo}, {hi});
}
TotalTimeConstraint::~TotalTimeConstraint() = default;

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> pts) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 1e-12) --k;
    h[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 1e-12) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  return h;
}

double PolygonMargin(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  double m = kInf;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d d = (b - a).normalized();
    m = std::min(m, (p - a).x() * (-d.y()) + (p - a).y() * d.x());
  }
  return m;
}

// --- dynamics -----------------------------------------------------------------------------------

namespace {
/// [a_n, a_{n+1}, b_n, b_{n+1}, (c_n, c_{n+1},) h] (3 each), nonlinear only in h.
nlp::Element IntegrationElement(const std::vector<int>& firsts, int h, int knot, int kind) {
  nlp::Element e;
  for (int first : firsts) append(e.vars, range(first, 3));
  e.vars.push_back(h);
  e.nonlinear = {static_cast<int>(e.vars.size()) - 1};
  e.knot = knot;
  e.kind = kind;
  return e;
}
}  // namespace

ComDynamicsConstraint::ComDynamicsConstraint(const StepLayout& L, const ContactSchedule& contact)
    : ElementConstraintSet("com_dynamics") {
  for (int n = 0; n + 1 < L.knots; ++n) {
    AddElement(IntegrationElement({L.r(n, 0), L.r(n + 1, 0), L.rd(n, 0), L.rdd(n, 0), L.rdd(n + 1, 0)},
                                  L.h(n), n, 0),
               zeros(3), zeros(3));
    AddElement(IntegrationElement({L.rd(n, 0), L.rd(n + 1, 0), L.rdd(n, 0), L.rdd(n + 1, 0)}, L.h(n), n, 2),
               zeros(3), zeros(3));
  }
  for (int n = 0; n < L.knots; ++n) {
    nlp::Element e;
    e.vars = range(L.rdd(n, 0), 3);
    for (int leg = 0; leg < 4; ++leg) {
      if (contact[static_cast<std::size_t>(n)][static_cast<std::size_t>(leg)]) append(e.vars, range(L.f(n, leg, 0), 3));
    }
    e.knot = n;
    e.kind = 1;
    AddElement(e, zeros(3), zeros(3));
  }
}
ComDynamicsConstraint::~ComDynamicsConstraint() = default;

AngularMomentumDynamicsConstraint::AngularMomentumDynamicsConstraint(
    const StepLayout& L, const ContactSchedule& contact,
    const std::vector<std::array<Eigen::Vector3d, 4>>& points)
    : ElementConstraintSet("angular_momentum_dynamics"), contact_(contact), points_(points) {
  for (int n = 0; n + 1 < L.knots; ++n) {
    AddElement(IntegrationElement({L.H(n, 0), L.H(n + 1, 0), L.Hd(n, 0), L.Hd(n + 1, 0)}, L.h(n), n, 0),
               zeros(3), zeros(3));
  }
  for (int n = 0; n < L.knots; ++n) {
    nlp::Element e;
    e.vars = range(L.Hd(n, 0), 3);
    append(e.vars, range(L.r(n, 0), 3));
    for (int leg = 0; leg < 4; ++leg) {
      if (contact[static_cast<std::size_t>(n)][static_cast<std::size_t>(leg)]) append(e.vars, range(L.f(n, leg, 0), 3));
    }
    e.nonlinear = {3, 4, 5};  // bilinear in r and f: affine in f once r is fixed
    e.knot = n;
    e.kind = 1;
    AddElement(e, zeros(3), zeros(3));
  }
}
AngularMomentumDynamicsConstraint::~AngularMomentumDynamicsConstraint() = default;

}  // namespace spot_wbc

#include "spot_kinematics/gait.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "spot_kinematics/data.h"
#include "terrain_io/terrain.h"
#include "spot_kinematics/kinematics.h"

namespace spot_kinematics {
namespace {

using Feet = std::array<Eigen::Vector3d, kNumLegs>;
constexpr double kInf = std::numeric_limits<double>::infinity();

double EdgeDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    double orientation) {
  const Eigen::Vector2d e = b - a;
  const double len = e.norm();
  if (len == 0.0) return -kInf;
  const Eigen::Vector2d d = p - a;
  return orientation * (e.x() * d.y() - e.y() * d.x()) / len;
}

Eigen::Vector2d ClosestOnSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double t = e.squaredNorm() > 0.0 ? std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0)
                                         : 0.0;
  return a + t * e;
}

/// Min signed edge distance (positive inside) for a convex polygon of either orientation.
template <typename Poly>
double PolygonMargin(const Eigen::Vector2d& p, const Poly& poly) {
  const std::size_t n = poly.size();
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % n];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  if (area2 == 0.0) return -kInf;  // degenerate: no interior
  const double orient = area2 > 0.0 ? 1.0 : -1.0;
  double m = kInf;
  for (std::size_t i = 0; i < n; ++i) {
    m = std::min(m, EdgeDistance(p, poly[i], poly[(i + 1) % n], orient));
  }
  return m;
}

/// Closest point of a convex polygon (p itself if inside).
Eigen::Vector2d ClosestInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  if (PolygonMargin(p, poly) >= 0.0) return p;
  Eigen::Vector2d best = poly[0];
  double bd = kInf;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d c = ClosestOnSegment(p, poly[i], poly[(i + 1) % poly.size()]);
    if ((c - p).norm() < bd) {
      bd = (c - p).norm();
      best = c;
    }
  }
  return best;
}

/// Signed margin of p inside the convex hull of four points: the best of the four triangles
/// (>= 0 iff inside the hull; a lower bound of the distance to the hull's boundary).
double HullMargin(const Eigen::Vector2d& p, const Feet& pts) {
  double best = -kInf;
  for (int skip = 0; skip < kNumLegs; ++skip) {
    std::array<Eigen::Vector2d, 3> t;
    int n = 0;
    for (int i = 0; i < kNumLegs; ++i) {
      if (i != skip) t[n++] = pts[i].head<2>();
    }
    best = std::max(best, PolygonMargin(p, t));
  }
  return best;
}

std::array<Eigen::Vector2d, 3> SupportTriangle(const Feet& feet, Leg swing) {
  std::array<Eigen::Vector2d, 3> tri;
  int n = 0;
  for (Leg leg : kAllLegs) {
    if (leg != swing) tri[n++] = feet[LegIndex(leg)].head<2>();
  }
  return tri;
}

BodyPose interpolate(const BodyPose& a, const BodyPose& b, double t) {
  BodyPose p;
  p.xyz = (1.0 - t) * a.xyz + t * b.xyz;
  p.yaw = a.yaw + t * std::remainder(b.yaw - a.yaw, 2.0 * 3.14159265358979323846);
  return p;
}

double MeanZ(const Feet& f) { return (f[0].z() + f[1].z() + f[2].z() + f[3].z()) / 4.0; }

constexpr double kTwoPi = 2.0 * 3.14159265358979323846;

/// The body yaws a pose search may use: [lo, hi] (unwrapped, hi - lo < 2 pi; unlimited by
/// default). A yaw is mapped onto its 2 pi copy nearest the window's middle, then clamped.
struct YawWindow {
  double lo = -kInf, hi = kInf;
  /// Within `limit` of every yaw in `refs` (the intersection; empty if they are too far apart).
  static YawWindow around(std::initializer_list<double> refs, double limit) {
    YawWindow w;
    if (!(limit < kInf) || refs.size() == 0) return w;
    const double r0 = *refs.begin();
    w.lo = -kInf;
    w.hi = kInf;
    for (double r : refs) {
      const double u = r0 + std::remainder(r - r0, kTwoPi);
      w.lo = std::max(w.lo, u - limit);
      w.hi = std::min(w.hi, u + limit);
    }
    return w;
  }
  [[nodiscard]] bool limited() const { return lo > -kInf || hi < kInf; }
  [[nodiscard]] bool empty() const { return lo > hi; }
  [[nodiscard]] double clamp(double yaw) const {
    if (!limited()) return yaw;
    const double mid = 0.5 * (lo + hi);
    return std::clamp(mid + std::remainder(yaw - mid, kTwoPi), lo, hi);
  }
  /// True if yaw lies within the window (tolerance tol).
  [[nodiscard]] bool contains(double yaw, double tol = 1e-9) const {
    if (!limited()) return true;
    const double mid = 0.5 * (lo + hi);
    const double u = mid + std::remainder(yaw - mid, kTwoPi);
    return u >= lo - tol && u <= hi + tol;
  }
  /// True if yaw sits on an edge of a limited window (the limit was binding).
  [[nodiscard]] bool AtEdge(double yaw) const {
    if (!limited()) return false;
    const double mid = 0.5 * (lo + hi);
    const double u = mid + std::remainder(yaw - mid, kTwoPi);
    return std::abs(u - lo) < 1e-9 || std::abs(u - hi) < 1e-9;
  }
};

/// Why a phase could not be built.
struct Failure {
  std::optional<Leg> leg;
  std::string reason;
};

/// One configuration (four contacts at a body pose) as seen by the body-pose search.
struct Config {
  double leg_margin = -kInf;  ///< min LegWorkspaceMargin over the four legs (rad-like)
  Vector12d q = Vector12d::Zero();
};

/// Builds phases: IK, CoM and the body-pose search.
class PhaseBuilder {
 public:
  PhaseBuilder(const Model& model, const GaitOptions& opt) : model_(model), opt_(opt), data_(model) {}

  /// Contacts -> sphere-centre targets, then the four legs' margins and q at `body`.
  Config evaluate(const Feet& feet, const BodyPose& body) const {
    Config c;
    c.leg_margin = kInf;
    const Eigen::Isometry3d inv = body.transform().inverse();
    for (Leg leg : kAllLegs) {
      const int l = LegIndex(leg);
      Eigen::Vector3d q;
      const double m =
          LegWorkspaceMargin(model_, leg, inv * FootTargetFromContact(model_, feet[l]),
                             KneeBranch::kBackward, &q);
      c.q.segment<3>(3 * l) = q;
      c.leg_margin = std::min(c.leg_margin, m);
    }
    return c;
  }

  Eigen::Vector3d com(const BodyPose& body, const Vector12d& q) {
    return CenterOfMass(model_, data_, body.transform(), q);
  }

  /// The definitive check: "" if every leg is in reach and inside its limits (q, c filled),
  /// else the IK's reason naming the leg. LegWorkspaceMargin >= 0 is exactly IK success and
  /// yields the same angles; the full IK runs only to word a failure.
  std::string solve(const Feet& feet, const BodyPose& body, Vector12d& q, Eigen::Vector3d& c,
                    std::optional<Leg>& bad_leg, double* leg_margin = nullptr) {
    const Config cfg = evaluate(feet, body);
    if (leg_margin != nullptr) *leg_margin = cfg.leg_margin;
    if (cfg.leg_margin >= 0.0) {
      q = cfg.q;
      c = com(body, q);
      return "";
    }
    Feet targets;
    for (int l = 0; l < kNumLegs; ++l) targets[l] = FootTargetFromContact(model_, feet[l]);
    const IkResult ik = InverseKinematics(model_, body.transform(), targets);
    if (!ik.is_success()) {
      bad_leg = ik.failed_leg;
      return ik.message(model_);
    }
    q = ik.q;
    c = com(body, q);
    return "";
  }

  /// The plan's overall direction of travel (yaw), also tried by the grid fallback.
  void SetReferenceYaw(double yaw) { ref_yaw_ = yaw; }

  /// The plan's start pair comes from the terrain: it is exempt from min_foot_separation.
  void SetStartPair(const Eigen::Vector3d& left, const Eigen::Vector3d& right) {
    start_left_ = left;
    start_right_ = right;
  }

  std::string separation(const Feet& feet, std::optional<Leg>& bad_leg) const {
    for (int a = 0; a < kNumLegs; ++a) {
      for (int b = a + 1; b < kNumLegs; ++b) {
        if (a == LegIndex(Leg::kFrontLeft) && b == LegIndex(Leg::kFrontRight) &&
            feet[a] == start_left_ && feet[b] == start_right_) {
          continue;
        }
        if ((feet[a] - feet[b]).head<2>().norm() < opt_.min_foot_separation) {
          bad_leg = kAllLegs[b];
          return std::string(LegName(kAllLegs[a])) + " and " + std::string(LegName(kAllLegs[b])) +
                 " footholds closer than " + std::to_string(opt_.min_foot_separation) + " m";
        }
      }
    }
    return "";
  }

  /// Pattern (compass) search over (x, y, yaw) maximising score(pose), and over z in
  /// [z_lo, z_hi] if that range is not empty (a crouch; otherwise z is kept); yaw stays inside
  /// `yaws` (GaitOptions::max_yaw_change; pose.yaw must already be inside). Stops at
  /// `target`, when the x-y step falls below 4 mm, or after max_shift_iterations polls.
  template <typename Score>
  std::pair<BodyPose, double> climb(BodyPose pose, double s, Score&& score, double target,
                                    double z_lo = kInf, double z_hi = -kInf,
                                    const YawWindow& yaws = {}) {
    double step_xy = 0.04, step_yaw = 0.08, step_z = 0.02;
    const int dirs = z_lo < z_hi ? 8 : 6;
    for (int it = 0; it < std::max(1, opt_.max_shift_iterations) && s < target; ++it) {
      BodyPose best = pose;
      double best_s = s;
      for (int d = 0; d < dirs; ++d) {
        BodyPose c = pose;
        const double sign = (d % 2 == 0) ? 1.0 : -1.0;
        if (d < 2) c.xyz.x() += sign * step_xy;
        else if (d < 4) c.xyz.y() += sign * step_xy;
        else if (d < 6) c.yaw = yaws.clamp(c.yaw + sign * step_yaw);
        else c.xyz.z() = std::clamp(c.xyz.z() - sign * step_z, z_lo, z_hi);
        if (d >= 6 && c.xyz.z() == pose.xyz.z()) continue;
        if (d >= 4 && d < 6 && c.yaw == pose.yaw) continue;
        const double cs = score(c, best_s);
        if (cs > best_s) {
          best_s = cs;
          best = c;
        }
      }
      if (best_s > s) {
        pose = best;
        s = best_s;
      } else {
        step_xy /= 2.0;
        step_yaw /= 2.0;
        step_z /= 2.0;
        if (step_xy < 0.004) break;
      }
    }
    return {pose, s};
  }

  /// Grid over x-y (+-0.3 m, 6 cm) and three yaws around `centre`'s, and three around the plan's
  /// heading if that differs, at centre's z and at z_lo if lower: the fallback when the climb from the heuristic start ends
  /// infeasible (separate feasible islands, ridges of the min). Yaws outside `window` are
  /// clamped into it (duplicates dropped).
  template <typename Score>
  std::pair<BodyPose, double> grid(const BodyPose& centre, Score&& score, double z_lo = kInf,
                                   const YawWindow& window = {}) {
    BodyPose best = centre;
    double best_s = -kInf;
    std::vector<double> raw = {centre.yaw, centre.yaw - 0.25, centre.yaw + 0.25};
    if (std::abs(std::remainder(ref_yaw_ - centre.yaw, kTwoPi)) > 0.2) {
      raw.insert(raw.end(), {ref_yaw_, ref_yaw_ - 0.25, ref_yaw_ + 0.25});
    }
    std::vector<double> yaws;
    for (double y : raw) {
      const double c = window.clamp(y);
      if (std::none_of(yaws.begin(), yaws.end(),
                       [&](double o) { return std::abs(std::remainder(o - c, kTwoPi)) < 1e-9; })) {
        yaws.push_back(c);
      }
    }
    std::vector<double> zs = {centre.xyz.z()};
    if (z_lo < centre.xyz.z()) zs.push_back(z_lo);
    for (double z : zs) {
    for (double yaw : yaws) {
      for (int ix = -5; ix <= 5; ++ix) {
        for (int iy = -5; iy <= 5; ++iy) {
          BodyPose c = centre;
          c.xyz.x() += 0.06 * ix;
          c.xyz.y() += 0.06 * iy;
          c.xyz.z() = z;
          c.yaw = yaw;
          const double cs = score(c, best_s);
          if (cs > best_s) {
            best_s = cs;
            best = c;
          }
        }
      }
    }
    }
    return {best, best_s};
  }

  /// The body shift from `from` to `to` with `feet` planted: every leg in reach and inside its
  /// limits at t = 1/4, 1/2, 3/4 of the straight line, the CoM inside the four feet's hull at
  /// t = 1/2 (the end poses are checked by their phases).
  std::string transition(const Feet& feet, const BodyPose& from, const BodyPose& to,
                         std::optional<Leg>& bad_leg) {
    for (double t : {0.5, 0.25, 0.75}) {
      const BodyPose p = interpolate(from, to, t);
      const Config c = evaluate(feet, p);
      if (c.leg_margin < 0.0) {
        Vector12d q;
        Eigen::Vector3d com_unused;
        const std::string e = solve(feet, p, q, com_unused, bad_leg);
        if (!e.empty()) return e;
      }
      if (t == 0.5 && HullMargin(com(p, c.q).head<2>(), feet) < 0.0) {
        return "CoM leaves the support polygon";
      }
    }
    return "";
  }

  /// The support phase of `swing` moving from `before` to `after`, entered from the body pose
  /// `from` (the previous stance's).
  bool support(const Feet& before, const Feet& after, Leg swing, const BodyPose& from,
               const Eigen::Vector3d& from_com, SupportPhase& out, Failure& why, bool thorough) {
    const auto tri = SupportTriangle(before, swing);
    const double z = 0.5 * (MeanZ(before) + MeanZ(after)) + opt_.body.height;
    // The last complete evaluation, reused by the final check when it is the chosen pose.
    struct {
      BodyPose p;
      Config c0, c1;
      Eigen::Vector3d com0, com1;
      bool valid = false;
    } last;
    // score(p, floor): exact when >= floor; below floor it only guarantees a value < floor (the
    // remaining terms, the CoM's forward kinematics above all, are skipped).
    auto score = [&](const BodyPose& p, double floor) {
      const Config c0 = evaluate(before, p);
      if (c0.leg_margin < floor) return c0.leg_margin;
      const Config c1 = evaluate(after, p);
      if (c1.leg_margin < floor) return c1.leg_margin;
      const Config cm = evaluate(before, interpolate(from, p, 0.5));
      const double legs = std::min({c0.leg_margin, c1.leg_margin, cm.leg_margin});
      if (legs < floor) return legs;
      last = {p, c0, c1, com(p, c0.q), com(p, c1.q), true};
      const double m0 = TriangleMargin(last.com0.head<2>(), tri[0], tri[1], tri[2]);
      const double m1 = TriangleMargin(last.com1.head<2>(), tri[0], tri[1], tri[2]);
      return std::min(legs, kComWeight * (std::min(m0, m1) - opt_.com_margin));
    };
    // Starts: the CoM (the previous stance's, from_com) moved onto the triangle shrunk by the
    // margin (the smallest shift) and onto the incentre; the CoM follows a body shift with the
    // legs planted at roughly 0.85.
    BodyPose start = from;
    start.xyz.z() = z;
    // The body may turn at most max_yaw_change from the previous stance (spot_wbc bounds the body
    // orientation around the mid-yaw of consecutive stances).
    const YawWindow yaws = YawWindow::around({from.yaw}, opt_.max_yaw_change);
    const Eigen::Vector2d c = from_com.head<2>();
    const double la = (tri[1] - tri[2]).norm(), lb = (tri[2] - tri[0]).norm(),
                 lc = (tri[0] - tri[1]).norm();
    const Eigen::Vector2d incentre = (la * tri[0] + lb * tri[1] + lc * tri[2]) / (la + lb + lc);
    const double inradius = TriangleMargin(incentre, tri[0], tri[1], tri[2]);
    if (!(inradius > opt_.com_margin)) {
      why = {swing, "support triangle too narrow for the CoM margin"};
      return false;
    }
    const double s = (inradius - opt_.com_margin - 1e-3) / inradius;
    std::vector<Eigen::Vector2d> shrunk;
    for (const auto& v : tri) shrunk.push_back(incentre + std::max(0.0, s) * (v - incentre));
    BodyPose best = start;
    double best_s = -kInf;
    for (const Eigen::Vector2d& goal : {ClosestInPolygon(c, shrunk), incentre}) {
      if (best_s >= kTargetScore) break;
      BodyPose p = start;
      p.xyz.head<2>() += (goal - c) / 0.85;
      const double ps = score(p, best_s);
      if (ps > best_s) {
        best_s = ps;
        best = p;
      }
    }
    const double z_lo = z - opt_.max_crouch;
    std::tie(best, best_s) = climb(best, best_s, score, kTargetScore, z_lo, z, yaws);
    if (best_s < 0.0 && thorough) {
      BodyPose centre = start;
      centre.xyz.head<2>() += (incentre - c) / 0.85;
      auto [g, gs] = grid(centre, score, z_lo, yaws);
      std::tie(best, best_s) = climb(g, gs, score, kTargetScore, z_lo, z, yaws);
    }
    // The yaw limit, when it bounds the chosen pose, is part of any failure's reason.
    const std::string yaw_note = yaws.AtEdge(best.yaw) ? YawNote() : std::string();
    if (!yaws.contains(best.yaw)) {  // cannot happen: the search clamps; kept as the definitive check
      why = {swing, "support pose turns the body more than max_yaw_change"};
      return false;
    }
    // Definitive checks at the chosen pose: IK of both configurations, CoM margins, the shift.
    SupportPhase sp;
    sp.body = best;
    std::optional<Leg> bad;
    double lm0 = 0.0, lm1 = 0.0;
    const bool cached = last.valid && last.p.xyz == best.xyz && last.p.yaw == best.yaw &&
                        last.c0.leg_margin >= 0.0 && last.c1.leg_margin >= 0.0;
    if (cached) {
      sp.q_liftoff = last.c0.q;
      sp.q_touchdown = last.c1.q;
      sp.com_liftoff = last.com0;
      sp.com_touchdown = last.com1;
      lm0 = last.c0.leg_margin;
      lm1 = last.c1.leg_margin;
    } else {
      if (auto e = solve(before, best, sp.q_liftoff, sp.com_liftoff, bad, &lm0); !e.empty()) {
        why = {bad, e + " (swing lift-off)" + yaw_note};
        return false;
      }
      if (auto e = solve(after, best, sp.q_touchdown, sp.com_touchdown, bad, &lm1); !e.empty()) {
        why = {bad, e + " (swing touch-down)" + yaw_note};
        return false;
      }
    }
    sp.margin = std::min(TriangleMargin(sp.com_liftoff.head<2>(), tri[0], tri[1], tri[2]),
                         TriangleMargin(sp.com_touchdown.head<2>(), tri[0], tri[1], tri[2]));
    if (sp.margin < opt_.com_margin) {
      why = {swing, "no body pose keeps the CoM " + std::to_string(opt_.com_margin) +
                        " m inside the support triangle with every leg in reach" + yaw_note};
      return false;
    }
    if (auto e = transition(before, from, best, bad); !e.empty()) {
      why = {bad, e + " (body shift to the support pose)" + yaw_note};
      return false;
    }
    sp.leg_margin = std::min(lm0, lm1);
    out = sp;
    return true;
  }

  /// The stance on `feet`, reached from the support pose `from`: the paper's body pose when it is
  /// feasible, else the pose found by the search (Stance::body_adjusted). The body yaw stays
  /// inside `yaws` (within max_yaw_change of the previous stance and of `from`); a paper pose
  /// outside it counts as infeasible and the search starts from it with the yaw clamped.
  bool stance(const Feet& feet, const std::optional<BodyPose>& from, Stance& out, Failure& why,
              bool thorough = true, const YawWindow& yaws = {}) {
    if (yaws.empty()) {
      why = {std::nullopt, "no body yaw within max_yaw_change of both the previous stance and "
                           "the support pose"};
      return false;
    }
    std::optional<Leg> bad;
    if (auto e = separation(feet, bad); !e.empty()) {
      why = {bad, e};
      return false;
    }
    const BodyPose paper = BodyPoseFromFootholds(feet, opt_.body);
    struct {
      BodyPose p;
      Config c;
      Eigen::Vector3d com;
      bool valid = false;
    } last;  // see support()
    auto score = [&](const BodyPose& p, double floor) {  // see support()
      const Config c = evaluate(feet, p);
      double legs = c.leg_margin;
      if (legs < floor) return legs;
      if (from) legs = std::min(legs, evaluate(feet, interpolate(*from, p, 0.5)).leg_margin);
      if (legs < floor) return legs;
      last = {p, c, com(p, c.q), true};
      return std::min(legs, kComWeight * HullMargin(last.com.head<2>(), feet));
    };
    BodyPose best = paper;
    best.yaw = yaws.clamp(paper.yaw);
    double best_s = score(best, -kInf);
    out.body_adjusted = best_s < 0.0 || best.yaw != paper.yaw;
    if (best_s < 0.0) {
      std::tie(best, best_s) = climb(best, best_s, score, kTargetScore, kInf, -kInf, yaws);
      if (best_s < 0.0 && thorough) {
        BodyPose centre = paper;
        centre.yaw = yaws.clamp(paper.yaw);
        auto [g, gs] = grid(centre, score, kInf, yaws);
        std::tie(best, best_s) = climb(g, gs, score, kTargetScore, kInf, -kInf, yaws);
      }
    }
    const std::string yaw_note = yaws.AtEdge(best.yaw) ? YawNote() : std::string();
    if (!yaws.contains(best.yaw)) {  // cannot happen: the search clamps; the definitive check
      why = {std::nullopt, "stance turns the body more than max_yaw_change"};
      return false;
    }
    out.feet = feet;
    out.body = best;
    if (last.valid && last.p.xyz == best.xyz && last.p.yaw == best.yaw &&
        last.c.leg_margin >= 0.0) {
      out.q = last.c.q;
      out.com = last.com;
    } else if (auto e = solve(feet, best, out.q, out.com, bad); !e.empty()) {
      why = {bad, e + yaw_note};
      return false;
    }
    if (!InsideConvexHull(out.com.head<2>(), feet, 0.0)) {
      why = {std::nullopt, "CoM outside the stance support polygon" + yaw_note};
      return false;
    }
    if (from) {
      if (auto e = transition(feet, *from, best, bad); !e.empty()) {
        why = {bad, e + " (body shift after touch-down)" + yaw_note};
        return false;
      }
    }
    return true;
  }

  /// `swing` moves to `target` from stance `prev`: the support phase, then the new stance.
  /// thorough = false skips the grid fallback (a cheap first pass).
  bool step(const Stance& prev, Leg swing, const Eigen::Vector3d& target, Stance& next,
            Failure& why, bool thorough) {
    Feet after = prev.feet;
    after[LegIndex(swing)] = target;
    std::optional<Leg> bad;
    if (auto e = separation(after, bad); !e.empty()) {
      why = {bad, e};
      return false;
    }
    SupportPhase sp;
    if (!support(prev.feet, after, swing, prev.body, prev.com, sp, why, thorough)) return false;
    if (!stance(after, sp.body, next, why, thorough,
                YawWindow::around({prev.body.yaw, sp.body.yaw}, opt_.max_yaw_change))) {
      return false;
    }
    next.swing = swing;
    next.support = sp;
    return true;
  }

  /// Appended to a failure's reason when max_yaw_change bounded the pose that failed.
  std::string YawNote() const {
    return " (body yaw held within max_yaw_change = " + std::to_string(opt_.max_yaw_change) +
           " rad of the previous pose)";
  }

  /// Weight of the CoM margin against the legs' angular margins in the search (rad per m).
  static constexpr double kComWeight = 4.0;
  /// The search stops once every leg is 0.1 rad from its limits and the CoM 0.025 m beyond
  /// the required margin.
  static constexpr double kTargetScore = 0.05;

 private:
  const Model& model_;
  const GaitOptions& opt_;
  Data data_;
  double ref_yaw_ = 0.0;
  Eigen::Vector3d start_left_ = Eigen::Vector3d::Constant(kInf);
  Eigen::Vector3d start_right_ = Eigen::Vector3d::Constant(kInf);
};

}  // namespace

double TriangleMargin(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  return PolygonMargin(p, std::array<Eigen::Vector2d, 3>{a, b, c});
}

bool InsideConvexHull(const Eigen::Vector2d& p, const std::array<Eigen::Vector3d, kNumLegs>& pts,
                      double tol) {
  return HullMargin(p, pts) >= -tol;
}

namespace {

/// Hind-pair stagger (m, along the heading) beyond which a hind candidate is tried late.
constexpr double kHindStagger = 0.35;

/// A front step of the plan; history_index = index of its foothold in its side's history.
struct FrontStep {
  int plan_step;
  int side;  // 0 left, 1 right
  Eigen::Vector3d foothold;
  int history_index;
};

/// The plan's front steps (zero steps dropped) and, per side, the front footholds in order
/// (index 0: the start).
struct FrontSteps {
  std::vector<FrontStep> steps;
  std::array<std::vector<Eigen::Vector3d>, 2> history;
};

FrontSteps FrontStepsOf(const PairPlan& plan) {
  const PlanStep& s0 = plan.steps.front();
  FrontSteps out;
  out.history = {{{s0.left}, {s0.right}}};
  for (std::size_t i = 1; i < plan.steps.size(); ++i) {
    const PlanStep& ps = plan.steps[i];
    if (!ps.moved) continue;
    const int side = *ps.moved == Side::kLeft ? 0 : 1;
    const Eigen::Vector3d& f = side == 0 ? ps.left : ps.right;
    auto& h = out.history[static_cast<std::size_t>(side)];
    if ((f - h.back()).norm() <= 1e-12) continue;  // a zero step
    h.push_back(f);
    out.steps.push_back({static_cast<int>(i), side, f, static_cast<int>(h.size()) - 1});
  }
  return out;
}

/// The plan's overall heading: from the first to the last midpoint of the front feet (+x if
/// they coincide).
Eigen::Vector2d PlanHeading(const PairPlan& plan) {
  const Eigen::Vector2d mid0 = ((plan.steps.front().left + plan.steps.front().right) / 2).head<2>();
  const Eigen::Vector2d midN = ((plan.steps.back().left + plan.steps.back().right) / 2).head<2>();
  Eigen::Vector2d heading = midN - mid0;
  if (heading.norm() < 1e-6) heading = Eigen::Vector2d::UnitX();
  return heading.normalized();
}

/// Candidate footholds near an ideal point: on flat ground (no stones) the point itself at
/// z_flat; else per stone the nearest point, the centroid and the vertices, the ten nearest
/// first (with their distance to the ideal point).
std::vector<std::pair<double, Eigen::Vector3d>> NearbyFootholds(const Terrain& terrain,
                                                                const Eigen::Vector2d& ideal, double z_flat) {
  std::vector<std::pair<double, Eigen::Vector3d>> c;
  if (terrain.stones.empty()) c.push_back({0.0, Eigen::Vector3d(ideal.x(), ideal.y(), z_flat)});
  for (const Stone& st : terrain.stones) {
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    for (const auto& v : st.polygon) centroid += v / static_cast<double>(st.polygon.size());
    std::vector<Eigen::Vector2d> pts = {ClosestInPolygon(ideal, st.polygon), centroid};
    pts.insert(pts.end(), st.polygon.begin(), st.polygon.end());
    for (const Eigen::Vector2d& p : pts) c.push_back({(p - ideal).norm(), Eigen::Vector3d(p.x(), p.y(), st.z)});
  }
  std::stable_sort(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (c.size() > 10) c.resize(10);
  return c;
}

struct StartPair {
  double cost;
  Eigen::Vector3d rl, rr;
};

/// Start pairs of hind feet: about one hip spacing behind the front feet along the heading (a
/// few spacing factors: the first decision of the search), every combination of the candidates
/// that keeps the hind feet behind the front foot of their side, the left one left of the right
/// one, min_foot_separation to every other foot, and a support triangle for either front foot's
/// first swing that can hold the CoM margin (inradius >= com_margin + 1 cm); the least total
/// distance to the ideal points first, at most 12.
std::vector<StartPair> StartPairs(const PlanStep& s0, const Terrain& terrain, const GaitOptions& options,
                                  const Eigen::Vector2d& heading, double spacing) {
  const Eigen::Vector2d left_normal(-heading.y(), heading.x());
  auto inradius = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
    const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    const Eigen::Vector2d i = (la * a + lb * b + lc * c) / std::max(la + lb + lc, 1e-300);
    return TriangleMargin(i, a, b, c);
  };
  auto far = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return (a - b).head<2>().norm() >= options.min_foot_separation;
  };
  std::vector<StartPair> starts;
  for (double f : {0.7, 0.85, 1.0, 0.55, 1.15}) {
    const auto cl = NearbyFootholds(terrain, s0.left.head<2>() - f * spacing * heading, s0.left.z());
    const auto cr = NearbyFootholds(terrain, s0.right.head<2>() - f * spacing * heading, s0.right.z());
    for (const auto& candidate_l : cl) {
      // Named references, not structured bindings: a C++17 lambda below cannot capture those.
      const double dl = candidate_l.first;
      const Eigen::Vector3d& pl = candidate_l.second;
      for (const auto& candidate_r : cr) {
        const double dr = candidate_r.first;
        const Eigen::Vector3d& pr = candidate_r.second;
        const bool behind = (s0.left - pl).head<2>().dot(heading) > 0.0 &&
                            (s0.right - pr).head<2>().dot(heading) > 0.0;
        if (!behind || !far(pl, pr) || !far(pl, s0.left) || !far(pl, s0.right) ||
            !far(pr, s0.left) || !far(pr, s0.right) || (pl - pr).head<2>().dot(left_normal) < 0.0) {
          continue;
        }
        const double need = options.com_margin + 0.01;
        if (inradius(s0.right.head<2>(), pl.head<2>(), pr.head<2>()) < need ||
            inradius(s0.left.head<2>(), pl.head<2>(), pr.head<2>()) < need) {
          continue;
        }
        const bool dup = std::any_of(starts.begin(), starts.end(), [&](const StartPair& q) {
          return (q.rl - pl).norm() < 1e-9 && (q.rr - pr).norm() < 1e-9;
        });
        if (!dup) starts.push_back({dl + dr, pl, pr});
      }
    }
  }
  std::stable_sort(starts.begin(), starts.end(),
                   [](const StartPair& a, const StartPair& b) { return a.cost < b.cost; });
  if (starts.size() > 12) starts.resize(12);
  return starts;
}

/// Depth-first search over the hind-foot decisions (the front steps are fixed by the plan).
/// Decisions (levels): the initial hind pair; after front step j, the hind foot of the same side
/// (the paper's step; "no step" is its last option) and then the other hind foot (a catch-up
/// step; "no step" is its first option, so it steps only when backtracking needs it, e.g. after
/// a run of front steps on one side that would strand that hind foot).
class HindSearch {
 public:
  HindSearch(const Model& model, const PairPlan& plan, const Terrain& terrain, const GaitOptions& options,
             GaitResult& res)
      : options_(options), res_(res), pb_(model, options), s0_(plan.steps.front()),
        centerline_(terrain.centerline) {
    pb_.SetStartPair(s0_.left, s0_.right);
    FrontSteps fs = FrontStepsOf(plan);
    fronts_ = std::move(fs.steps);
    history_ = std::move(fs.history);
    // A course that turns: its heading at the start; else the plan's overall heading.
    const Eigen::Vector2d heading =
        centerline_.size() >= 2
            ? terrain_io::CenterlineDirection(centerline_, (0.5 * (s0_.left + s0_.right)).head<2>())
            : PlanHeading(plan);
    pb_.SetReferenceYaw(std::atan2(heading.y(), heading.x()));
    spacing_ = model.leg(Leg::kFrontLeft).hip_x_origin.x() - model.leg(Leg::kRearLeft).hip_x_origin.x();
    starts_ = StartPairs(s0_, terrain, options, heading, spacing_);
    // Per front step j, the index of each side's current front foothold in its history.
    current_.resize(fronts_.size());
    std::array<int, 2> cur = {0, 0};
    for (std::size_t j = 0; j < fronts_.size(); ++j) {
      cur[static_cast<std::size_t>(fronts_[j].side)] = fronts_[j].history_index;
      current_[j] = cur;
    }
  }

  /// Fills res (stances, status, counts, the failure of the deepest attempt).
  void Run() {
    Level init{Kind::kStart, -1, -1, 0, hind_at_, {}, 0, {}};
    for (std::size_t k = 0; k < starts_.size(); ++k) init.options.push_back({static_cast<int>(k), false});
    levels_.push_back(init);
    if (starts_.empty()) {
      Record(-1, 0, {Leg::kRearLeft, "initial stance: no hind footholds behind the front feet that "
                                     "keep min_foot_separation"});
    }
    bool ok = Advance(levels_.back());
    if (!ok) levels_.clear();
    std::size_t j = 0;
    int backtracks = 0;
    while (ok && j < fronts_.size()) {
      const FrontStep& fs = fronts_[j];
      const Leg front = fs.side == 0 ? Leg::kFrontLeft : Leg::kFrontRight;
      Stance next;
      Failure why;
      FollowCourse(res_.stances.back().feet);
      const bool stepped = pb_.step(res_.stances.back(), front, fs.foothold, next, why, false) ||
                           pb_.step(res_.stances.back(), front, fs.foothold, next, why, true);
      if (stepped) {
        res_.stances.push_back(next);
        levels_.push_back(MakeLevel(Kind::kSameSide, static_cast<int>(j), fs.side));
        Advance(levels_.back());
        PushCatchUp(static_cast<int>(j));
        ++j;
        continue;
      }
      Record(static_cast<int>(j), fs.plan_step, Failure{front, why.reason});
      // Backtrack to the latest decision with an untried option.
      ok = false;
      while (!levels_.empty() && backtracks < options_.max_backtracks) {
        ++backtracks;
        Level& L = levels_.back();
        if (Advance(L)) {
          const int lj = L.j;
          if (L.kind == Kind::kSameSide) PushCatchUp(lj);
          j = static_cast<std::size_t>(lj + 1);
          ok = true;
          break;
        }
        levels_.pop_back();
      }
    }
    res_.backtracks = backtracks;
    if (!ok) {
      res_.status = GaitStatus::kUnreachable;
      res_.stances = std::move(deepest_stances_);
      res_.failed_plan_step = deepest_step_;
      res_.failed_leg = deepest_why_.leg;
      res_.message = "plan step " + std::to_string(deepest_step_) +
                     (deepest_why_.leg ? ", " + std::string(LegName(*deepest_why_.leg)) : std::string()) +
                     ": " + deepest_why_.reason;
      return;
    }
    res_.hind_steps_skipped = 0;
    res_.catch_up_steps = 0;
    for (const Level& L : levels_) {
      const int chosen = L.options[L.next - 1].c;
      if (L.kind == Kind::kSameSide && chosen < 0) ++res_.hind_steps_skipped;
      if (L.kind == Kind::kCatchUp && chosen >= 0) ++res_.catch_up_steps;
    }
    res_.status = GaitStatus::kSuccess;
  }

 private:
  enum class Kind { kStart, kSameSide, kCatchUp };
  struct Option {
    int c;  // start pair index, or history index of the foothold, or -1: no step
    bool thorough;
  };
  struct Level {
    Kind kind;
    int j;     // front step (-1 for the start)
    int side;  // side of the hind foot decided (0 left, 1 right)
    std::size_t stance_count;  // stances before this decision's stance
    std::array<int, 2> hind_at;
    std::vector<Option> options;
    std::size_t next = 0;
    std::vector<int> cheap_ok;  // candidates that succeeded in the cheap pass
  };

  /// Keeps the failure of the deepest front step reached (the result's message if all fail).
  void Record(int j, int plan_step, const Failure& why) {
    if (j > deepest_) {
      deepest_ = j;
      deepest_why_ = why;
      deepest_step_ = plan_step;
      deepest_stances_ = res_.stances;
    }
  }

  /// Candidate footholds for the hind foot of `side` after front step j: earlier front footholds
  /// of that side ahead of the hind foot, vacated by the front foot and at least half the hip
  /// spacing behind it along the body's heading (a hind foot next to or ahead of its front foot
  /// shortens or twists the body), nearest first to (hip spacing - last front step / 2) behind,
  /// which centres the front-hind distance on the hip spacing over the next front step;
  /// candidates that leave the hind pair staggered by more than kHindStagger come after the
  /// others. Every candidate is tried cheaply, then (if it failed) with the search's grid
  /// fallback.
  Level MakeLevel(Kind kind, int j, int side) {
    Level L{kind, j, side, res_.stances.size(), hind_at_, {}, 0, {}};
    const auto& h = history_[static_cast<std::size_t>(side)];
    const int cur = current_[static_cast<std::size_t>(j)][static_cast<std::size_t>(side)];
    const Stance& now = res_.stances.back();
    const Eigen::Vector2d u(std::cos(now.body.yaw), std::sin(now.body.yaw));
    const Eigen::Vector3d& front = h[static_cast<std::size_t>(cur)];
    const double len = cur > 0 ? (front - h[static_cast<std::size_t>(cur - 1)]).head<2>().norm() : 0.0;
    const double want = spacing_ - 0.5 * len;
    auto behind = [&](int c) { return (front - h[static_cast<std::size_t>(c)]).head<2>().dot(u); };
    const Eigen::Vector3d& other_hind = now.feet[LegIndex(side == 0 ? Leg::kRearRight : Leg::kRearLeft)];
    auto stagger = [&](int c) {
      return std::max(0.0, std::abs((h[static_cast<std::size_t>(c)] - other_hind).head<2>().dot(u)) -
                               kHindStagger);
    };
    std::vector<int> cand;
    for (int c = cur - 1; c > hind_at_[static_cast<std::size_t>(side)]; --c) {
      if (behind(c) >= 0.5 * spacing_) cand.push_back(c);
    }
    std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) {
      const double sa = stagger(a), sb = stagger(b);
      if (std::abs(sa - sb) > 1e-9) return sa < sb;
      return std::abs(behind(a) - want) < std::abs(behind(b) - want) - 1e-9;
    });
    // A catch-up step comes first only if this hind foot lags more than the hip spacing behind
    // its front foot; otherwise "no step" is its first option.
    const Eigen::Vector3d& hind_now = now.feet[LegIndex(side == 0 ? Leg::kRearLeft : Leg::kRearRight)];
    const bool lagging = (front - hind_now).head<2>().dot(u) > spacing_;
    const bool step_first = kind == Kind::kSameSide || lagging;
    if (!step_first) L.options.push_back({-1, false});
    for (int c : cand) L.options.push_back({c, false});
    for (int c : cand) L.options.push_back({c, true});
    if (step_first) L.options.push_back({-1, false});
    return L;
  }

  /// Tries the level's remaining options; true when one produced its stance (or "no step").
  bool Advance(Level& L) {
    res_.stances.resize(L.stance_count);
    hind_at_ = L.hind_at;
    const int FL = LegIndex(Leg::kFrontLeft), FR = LegIndex(Leg::kFrontRight);
    const int RL = LegIndex(Leg::kRearLeft), RR = LegIndex(Leg::kRearRight);
    while (L.next < L.options.size()) {
      const Option opt = L.options[L.next++];
      if (L.kind == Kind::kStart) {
        Feet feet;
        feet[FL] = s0_.left;
        feet[FR] = s0_.right;
        feet[RL] = starts_[static_cast<std::size_t>(opt.c)].rl;
        feet[RR] = starts_[static_cast<std::size_t>(opt.c)].rr;
        Stance st;
        Failure why;
        if (pb_.stance(feet, std::nullopt, st, why)) {
          res_.stances.push_back(st);
          return true;
        }
        why.reason = "initial stance: " + why.reason;
        Record(-1, 0, why);
        continue;
      }
      if (opt.c < 0) return true;  // no step
      if (opt.thorough && std::find(L.cheap_ok.begin(), L.cheap_ok.end(), opt.c) != L.cheap_ok.end()) {
        continue;  // already explored from its cheap success
      }
      const Leg hind = L.side == 0 ? Leg::kRearLeft : Leg::kRearRight;
      Stance hs;
      Failure why;
      FollowCourse(res_.stances.back().feet);
      if (pb_.step(res_.stances.back(), hind,
                   history_[static_cast<std::size_t>(L.side)][static_cast<std::size_t>(opt.c)], hs, why,
                   opt.thorough)) {
        if (!opt.thorough) L.cheap_ok.push_back(opt.c);
        res_.stances.push_back(hs);
        hind_at_[static_cast<std::size_t>(L.side)] = opt.c;
        return true;
      }
    }
    return false;
  }

  /// With a course: the grid fallback's reference yaw is the course heading at the front feet'
  /// midpoint (the body follows the turn); without one it stays the plan's overall heading.
  void FollowCourse(const Feet& feet) {
    if (centerline_.size() < 2) return;
    const Eigen::Vector2d mid = (0.5 * (feet[LegIndex(Leg::kFrontLeft)] + feet[LegIndex(Leg::kFrontRight)])).head<2>();
    const Eigen::Vector2d d = terrain_io::CenterlineDirection(centerline_, mid);
    pb_.SetReferenceYaw(std::atan2(d.y(), d.x()));
  }

  /// After front step j: the catch-up decision for the other hind foot (always succeeds: "no
  /// step" is among its options).
  void PushCatchUp(int j) {
    levels_.push_back(MakeLevel(Kind::kCatchUp, j, 1 - fronts_[static_cast<std::size_t>(j)].side));
    Advance(levels_.back());
  }

  const GaitOptions& options_;
  GaitResult& res_;
  PhaseBuilder pb_;
  const PlanStep& s0_;
  const std::vector<Eigen::Vector2d>& centerline_;
  std::vector<FrontStep> fronts_;
  std::array<std::vector<Eigen::Vector3d>, 2> history_;
  double spacing_ = 0.0;
  std::vector<StartPair> starts_;
  std::vector<std::array<int, 2>> current_;
  std::array<int, 2> hind_at_ = {-1, -1};  // history index the hind foot stands on (-1: start)
  std::vector<Level> levels_;
  int deepest_ = -2;
  Failure deepest_why_;
  int deepest_step_ = 0;
  std::vector<Stance> deepest_stances_;
};

}  // namespace

GaitResult BuildGait(const Model& model, const PairPlan& plan, const Terrain& terrain,
                     const GaitOptions& options) {
  if (plan.steps.empty()) throw std::invalid_argument("plan has no steps: expected >= 1, got 0");
  for (double margin : options.preferred_com_margins) {
    if (!(margin > options.com_margin)) continue;
    GaitOptions preferred = options;
    preferred.com_margin = margin;
    preferred.preferred_com_margins.clear();
    GaitResult res;
    HindSearch(model, plan, terrain, preferred, res).Run();
    if (res.is_success()) {
      res.com_margin = margin;
      return res;
    }
  }
  GaitResult res;
  HindSearch(model, plan, terrain, options, res).Run();
  res.com_margin = options.com_margin;
  return res;
}

}  // namespace spot_kinematics

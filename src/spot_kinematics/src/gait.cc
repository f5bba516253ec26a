#include "spot_kinematics/gait.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "spot_kinematics/data.h"
#include "spot_kinematics/kinematics.h"

namespace spot_kinematics {
namespace {

using Feet = std::array<Eigen::Vector3d, kNumLegs>;

double edgeDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    double orientation) {
  const Eigen::Vector2d e = b - a;
  const double len = e.norm();
  if (len == 0.0) return -std::numeric_limits<double>::infinity();
  const Eigen::Vector2d d = p - a;
  return orientation * (e.x() * d.y() - e.y() * d.x()) / len;
}

Eigen::Vector2d closestOnSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                 const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double t = e.squaredNorm() > 0.0 ? std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0)
                                         : 0.0;
  return a + t * e;
}

/// Min signed edge distance (positive inside) for a convex polygon of either orientation.
double polygonMargin(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  double area2 = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % poly.size()];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  const double orient = area2 >= 0.0 ? 1.0 : -1.0;
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    m = std::min(m, edgeDistance(p, poly[i], poly[(i + 1) % poly.size()], orient));
  }
  return m;
}

/// Closest point of a convex polygon, moved `inset` inward along the nearest edge normal.
Eigen::Vector2d closestInPolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  if (polygonMargin(p, poly) >= 0.0) return p;
  Eigen::Vector2d best = poly[0];
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d c = closestOnSegment(p, poly[i], poly[(i + 1) % poly.size()]);
    if ((c - p).norm() < bd) {
      bd = (c - p).norm();
      best = c;
    }
  }
  return best;
}

struct Evaluator {
  const Model& model;
  const GaitOptions& opt;
  Data data;

  /// IK of four contacts at a body pose; fills q and com. Returns an error text or "".
  std::string solve(const Feet& feet, const BodyPose& body, Vector12d& q, Eigen::Vector3d& com,
                    std::optional<Leg>& bad_leg) {
    Feet targets;
    for (int l = 0; l < kNumLegs; ++l) targets[l] = footTargetFromContact(model, feet[l]);
    const IkResult ik = inverseKinematics(model, body.transform(), targets);
    if (!ik.is_success()) {
      bad_leg = ik.failed_leg;
      return ik.message(model);
    }
    q = ik.q;
    com = centerOfMass(model, data, body.transform(), q);
    return "";
  }

  std::string separation(const Feet& feet, std::optional<Leg>& bad_leg) const {
    for (int a = 0; a < kNumLegs; ++a) {
      for (int b = a + 1; b < kNumLegs; ++b) {
        if ((feet[a] - feet[b]).head<2>().norm() < opt.min_foot_separation) {
          bad_leg = kAllLegs[b];
          return std::string(legName(kAllLegs[a])) + " and " + std::string(legName(kAllLegs[b])) +
                 " footholds closer than " + std::to_string(opt.min_foot_separation) + " m";
        }
      }
    }
    return "";
  }

  /// A four-foot stance at the paper's body pose.
  std::string stance(const Feet& feet, Stance& out, std::optional<Leg>& bad_leg) {
    if (auto e = separation(feet, bad_leg); !e.empty()) return e;
    out.feet = feet;
    out.body = bodyPoseFromFootholds(feet, opt.body);
    if (auto e = solve(feet, out.body, out.q, out.com, bad_leg); !e.empty()) return e;
    if (!insideConvexHull(out.com.head<2>(), feet)) return "CoM outside the stance support polygon";
    return "";
  }

  /// Support phase for `swing` moving from `before` to `after` (the other three feet equal).
  std::string support(const Feet& before, const Feet& after, Leg swing, const BodyPose& start,
                      SupportPhase& out, std::optional<Leg>& bad_leg) {
    std::array<Eigen::Vector2d, 3> tri;
    int n = 0;
    for (Leg leg : kAllLegs) {
      if (leg != swing) tri[n++] = before[legIndex(leg)].head<2>();
    }
    BodyPose body = start;
    body.xyz.z() = 0.0;
    for (const auto& f : before) body.xyz.z() += f.z() / 4.0;
    body.xyz.z() += opt.body.height;
    std::string err = "no body shift puts the CoM inside the support triangle";
    for (int it = 0; it < opt.max_shift_iterations; ++it) {
      Vector12d q0, q1;
      Eigen::Vector3d c0, c1;
      if (auto e = solve(before, body, q0, c0, bad_leg); !e.empty()) return e + " (swing lift-off)";
      if (auto e = solve(after, body, q1, c1, bad_leg); !e.empty()) return e + " (swing touch-down)";
      const double m0 = triangleMargin(c0.head<2>(), tri[0], tri[1], tri[2]);
      const double m1 = triangleMargin(c1.head<2>(), tri[0], tri[1], tri[2]);
      if (std::min(m0, m1) >= opt.com_margin) {
        out = {body, q0, q1, c0, c1, std::min(m0, m1)};
        return "";
      }
      // Shift the body by the CoM's distance to the triangle shrunk by the margin (plus 1 mm),
      // moving it toward the incentre; the CoM follows the body at ~85% (legs stay planted).
      const Eigen::Vector2d worst = (m0 < m1 ? c0 : c1).head<2>();
      const double la = (tri[1] - tri[2]).norm(), lb = (tri[2] - tri[0]).norm(),
                   lc = (tri[0] - tri[1]).norm();
      const Eigen::Vector2d incentre = (la * tri[0] + lb * tri[1] + lc * tri[2]) / (la + lb + lc);
      const double inradius = triangleMargin(incentre, tri[0], tri[1], tri[2]);
      const double need = opt.com_margin + 1e-3;
      if (inradius <= need) return "support triangle too narrow for the CoM margin";
      const double s = (inradius - need) / inradius;
      std::vector<Eigen::Vector2d> shrunk;
      for (const auto& v : tri) shrunk.push_back(incentre + s * (v - incentre));
      const Eigen::Vector2d target = closestInPolygon(worst, shrunk);
      body.xyz.head<2>() += target - worst;
    }
    bad_leg = swing;
    return err;
  }
};

}  // namespace

double triangleMargin(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                      const Eigen::Vector2d& c) {
  return polygonMargin(p, {a, b, c});
}

bool insideConvexHull(const Eigen::Vector2d& p, const std::array<Eigen::Vector3d, kNumLegs>& pts,
                      double tol) {
  // The hull of four points is the union of the four triangles they form.
  for (int skip = 0; skip < kNumLegs; ++skip) {
    std::vector<Eigen::Vector2d> t;
    for (int i = 0; i < kNumLegs; ++i) {
      if (i != skip) t.push_back(pts[i].head<2>());
    }
    if (polygonMargin(p, t) >= -tol) return true;
  }
  return false;
}

GaitResult buildGait(const Model& model, const PairPlan& plan, const Terrain& terrain,
                     const GaitOptions& options) {
  if (plan.steps.empty()) throw std::invalid_argument("plan has no steps: expected >= 1, got 0");
  GaitResult res;
  Evaluator ev{model, options, Data(model)};
  const int FL = legIndex(Leg::kFrontLeft), FR = legIndex(Leg::kFrontRight);
  const int RL = legIndex(Leg::kRearLeft), RR = legIndex(Leg::kRearRight);
  auto fail = [&](int step, std::optional<Leg> leg, const std::string& why) {
    res.status = GaitStatus::kUnreachable;
    res.failed_plan_step = step;
    res.failed_leg = leg;
    res.message = "plan step " + std::to_string(step) +
                  (leg ? ", " + std::string(legName(*leg)) : std::string()) + ": " + why;
    return res;
  };

  // Initial stance: hind feet one hip spacing behind the front feet along the plan heading.
  const PlanStep& s0 = plan.steps.front();
  const Eigen::Vector2d mid0 = ((s0.left + s0.right) / 2).head<2>();
  const Eigen::Vector2d midN = ((plan.steps.back().left + plan.steps.back().right) / 2).head<2>();
  Eigen::Vector2d heading = midN - mid0;
  if (heading.norm() < 1e-6) heading = Eigen::Vector2d::UnitX();
  heading.normalize();
  const double spacing = model.leg(Leg::kFrontLeft).hip_x_origin.x() -
                         model.leg(Leg::kRearLeft).hip_x_origin.x();
  auto hindStart = [&](const Eigen::Vector3d& front, const std::string& stone_name, double f) {
    Eigen::Vector2d p = front.head<2>() - f * spacing * heading;
    double z = front.z();
    const Stone* on = nullptr;
    for (const Stone& s : terrain.stones) {
      if (polygonMargin(p, s.polygon) >= 0.0) on = &s;
    }
    if (on == nullptr) on = terrain.find(stone_name);
    if (on != nullptr) {
      p = closestInPolygon(p, on->polygon);
      z = on->z;
    }
    return Eigen::Vector3d(p.x(), p.y(), z);
  };
  Stance st;
  std::optional<Leg> bad;
  std::string err = "no initial hind footholds found";
  for (double f : {1.0, 0.95, 1.05, 0.9, 1.1, 0.85, 0.8}) {
    Feet feet;
    feet[FL] = s0.left;
    feet[FR] = s0.right;
    feet[RL] = hindStart(s0.left, s0.left_stone, f);
    feet[RR] = hindStart(s0.right, s0.right_stone, f);
    bad.reset();
    err = ev.stance(feet, st, bad);
    if (err.empty()) break;
  }
  if (!err.empty()) return fail(0, bad, "initial stance: " + err);
  res.stances.push_back(st);

  // Front-foot foothold history per side; hind_at[side] = history index the hind foot is on.
  std::array<std::vector<Eigen::Vector3d>, 2> history = {{{s0.left}, {s0.right}}};
  std::array<int, 2> hind_at = {-1, -1};
  for (std::size_t i = 1; i < plan.steps.size(); ++i) {
    const PlanStep& ps = plan.steps[i];
    if (!ps.moved) continue;  // a zero step
    const int side = *ps.moved == Side::kLeft ? 0 : 1;
    const Leg front = side == 0 ? Leg::kFrontLeft : Leg::kFrontRight;
    const Leg hind = side == 0 ? Leg::kRearLeft : Leg::kRearRight;
    const Feet before = res.stances.back().feet;
    Feet after = before;
    after[legIndex(front)] = side == 0 ? ps.left : ps.right;
    Stance next;
    bad.reset();
    if (auto e = ev.stance(after, next, bad); !e.empty()) return fail(static_cast<int>(i), front, e);
    SupportPhase sp;
    if (auto e = ev.support(before, after, front, res.stances.back().body, sp, bad); !e.empty()) {
      return fail(static_cast<int>(i), front, e);
    }
    next.swing = front;
    next.support = sp;
    res.stances.push_back(next);
    history[side].push_back(after[legIndex(front)]);
    // Hind foot: the most advanced earlier front foothold that keeps everything feasible.
    bool stepped = false;
    const int newest = static_cast<int>(history[side].size()) - 2;  // exclude the current one
    for (int c = newest; c > hind_at[side]; --c) {
      Feet h = after;
      h[legIndex(hind)] = history[side][static_cast<std::size_t>(c)];
      Stance hs;
      std::optional<Leg> hb;
      if (!ev.stance(h, hs, hb).empty()) continue;
      SupportPhase hsp;
      if (!ev.support(after, h, hind, next.body, hsp, hb).empty()) continue;
      hs.swing = hind;
      hs.support = hsp;
      res.stances.push_back(hs);
      hind_at[side] = c;
      stepped = true;
      break;
    }
    if (!stepped) ++res.hind_steps_skipped;
  }
  res.status = GaitStatus::kSuccess;
  return res;
}

}  // namespace spot_kinematics

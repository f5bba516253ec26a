#pragma once
/// Independent checks of a built gait (the gait checks), from its stances alone: the
/// kinematics are re-run here (FK, CenterOfMass, whole-body IK at interpolated body poses), not
/// taken from the builder's own bookkeeping.
#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "spot_kinematics/body_pose.h"
#include "spot_kinematics/data.h"
#include "spot_kinematics/gait.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/kinematics.h"

namespace spot_kinematics::test {

inline bool SamePoint(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a - b).norm() <= 1e-12;
}

/// Every property the gait must have; the first violation is the failure message.
inline ::testing::AssertionResult ValidGait(const Model& m, const PairPlan& plan,
                                            const Terrain& terrain, const GaitResult& g,
                                            const GaitOptions& opt = {}) {
  auto fail = [](std::size_t k, const std::string& what) {
    std::ostringstream s;
    s << "stance " << k << ": " << what;
    return ::testing::AssertionFailure() << s.str();
  };
  if (!g.is_success()) return ::testing::AssertionFailure() << "gait failed: " << g.message;
  if (g.stances.empty()) return ::testing::AssertionFailure() << "no stances";
  const auto& st = g.stances;
  Data d(m);
  const int FL = 0, FR = 1, RL = 2, RR = 3;
  const PlanStep& s0 = plan.steps.front();

  // Start: the plan's front feet; hind feet behind them (along the plan heading), on stones.
  if (st[0].swing || !SamePoint(st[0].feet[FL], s0.left) || !SamePoint(st[0].feet[FR], s0.right)) {
    return fail(0, "does not start on the plan's start pair");
  }
  Eigen::Vector2d heading = ((plan.steps.back().left + plan.steps.back().right) -
                             (s0.left + s0.right)).head<2>();
  if (heading.norm() < 1e-6) heading = Eigen::Vector2d::UnitX();
  heading.normalize();
  for (int l : {RL, RR}) {
    const Eigen::Vector3d& front = st[0].feet[l - 2];
    if ((front - st[0].feet[l]).head<2>().dot(heading) <= 0.0) return fail(0, "hind foot not behind");
    if (!terrain.stones.empty()) {
      bool on = false;
      for (const Stone& s : terrain.stones) {
        // Inside the (convex) stone: every edge has the point on the same side (1e-9 slack).
        double sign = 0.0;
        bool inside = std::abs(s.z - st[0].feet[l].z()) < 1e-12;
        for (std::size_t i = 0; i < s.polygon.size() && inside; ++i) {
          const Eigen::Vector2d a = s.polygon[i], b = s.polygon[(i + 1) % s.polygon.size()];
          const Eigen::Vector2d e = b - a, p = st[0].feet[l].head<2>() - a;
          const double cr = (e.x() * p.y() - e.y() * p.x()) / e.norm();
          if (std::abs(cr) <= 1e-9) continue;
          if (sign == 0.0) sign = cr > 0 ? 1.0 : -1.0;
          inside = cr * sign > 0.0;
        }
        on = on || inside;
      }
      if (!on) return fail(0, "initial hind foot not on a stone");
    }
  }

  // Front swings reproduce the plan's footholds in order (zero steps dropped).
  std::vector<std::pair<int, Eigen::Vector3d>> plan_fronts;
  for (std::size_t i = 1; i < plan.steps.size(); ++i) {
    const PlanStep& a = plan.steps[i - 1];
    const PlanStep& b = plan.steps[i];
    if (!SamePoint(a.left, b.left)) plan_fronts.push_back({FL, b.left});
    if (!SamePoint(a.right, b.right)) plan_fronts.push_back({FR, b.right});
  }
  std::size_t next_front = 0;

  auto ik_ok = [&](const std::array<Eigen::Vector3d, kNumLegs>& feet, const BodyPose& body,
                  const Vector12d& q, std::string& why) {
    ForwardKinematics(m, d, body.transform(), q);
    for (int l = 0; l < kNumLegs; ++l) {
      if ((d.foot_position[l] - FootTargetFromContact(m, feet[l])).norm() > 1e-9) {
        why = "FK(q) misses foot " + std::to_string(l);
        return false;
      }
    }
    if (((q - m.q_lower).array() < -1e-12).any() || ((m.q_upper - q).array() < -1e-12).any()) {
      why = "q outside the joint limits";
      return false;
    }
    return true;
  };
  auto shift_ok = [&](const std::array<Eigen::Vector3d, kNumLegs>& feet, const BodyPose& a,
                     const BodyPose& b) {
    for (double t : {0.25, 0.5, 0.75}) {
      BodyPose p;
      p.xyz = (1 - t) * a.xyz + t * b.xyz;
      p.yaw = a.yaw + t * std::remainder(b.yaw - a.yaw, 2 * 3.14159265358979323846);
      std::array<Eigen::Vector3d, kNumLegs> targets;
      for (int l = 0; l < kNumLegs; ++l) targets[l] = FootTargetFromContact(m, feet[l]);
      if (!InverseKinematics(m, p.transform(), targets).is_success()) return false;
    }
    return true;
  };

  for (std::size_t k = 0; k < st.size(); ++k) {
    const Stance& s = st[k];
    std::string why;
    if (!ik_ok(s.feet, s.body, s.q, why)) return fail(k, why);
    const Eigen::Vector3d com = CenterOfMass(m, d, s.body.transform(), s.q);
    if ((com - s.com).norm() > 1e-12) return fail(k, "stored CoM differs from the model's");
    if (!InsideConvexHull(com.head<2>(), s.feet)) return fail(k, "CoM outside the support polygon");
    double zmean = 0.0;
    for (const auto& f : s.feet) zmean += f.z() / 4.0;
    if (std::abs(s.body.xyz.z() - zmean - opt.body.height) > 1e-12) return fail(k, "body height");
    const BodyPose paper = BodyPoseFromFootholds(s.feet, opt.body);
    if (!s.body_adjusted &&
        ((s.body.xyz - paper.xyz).norm() > 1e-12 || std::abs(s.body.yaw - paper.yaw) > 1e-12)) {
      return fail(k, "body is not the paper's pose although body_adjusted is false");
    }
    for (int a = 0; a < kNumLegs; ++a) {
      for (int b = a + 1; b < kNumLegs; ++b) {
        const bool start_pair = a == FL && b == FR && SamePoint(s.feet[FL], s0.left) &&
                                SamePoint(s.feet[FR], s0.right);
        if (!start_pair && (s.feet[a] - s.feet[b]).head<2>().norm() < opt.min_foot_separation) {
          return fail(k, "two footholds closer than min_foot_separation");
        }
      }
    }
    if (k == 0) continue;
    const Stance& p = st[k - 1];
    if (!s.swing || !s.support) return fail(k, "no swing / support phase");
    const int sw = LegIndex(*s.swing);
    int moved = 0;
    for (int l = 0; l < kNumLegs; ++l) {
      if (!SamePoint(s.feet[l], p.feet[l])) {
        ++moved;
        if (l != sw) return fail(k, "a non-swing foot moved");
      }
    }
    if (moved != 1) return fail(k, "exactly one foot must move, moved " + std::to_string(moved));
    if (IsFrontLeg(*s.swing)) {
      if (next_front >= plan_fronts.size() || plan_fronts[next_front].first != sw ||
          !SamePoint(plan_fronts[next_front].second, s.feet[sw])) {
        return fail(k, "front swing is not the plan's next front step");
      }
      ++next_front;
    } else {
      bool earlier = false;
      for (std::size_t j = 0; j < k; ++j) earlier |= SamePoint(st[j].feet[sw - 2], s.feet[sw]);
      if (!earlier) return fail(k, "hind foothold is not an earlier front foothold of its side");
    }
    // Support phase: IK at lift-off and touch-down, CoM inside the three stance feet's triangle.
    const SupportPhase& sp = *s.support;
    if (!ik_ok(p.feet, sp.body, sp.q_liftoff, why)) return fail(k, "lift-off: " + why);
    if (!ik_ok(s.feet, sp.body, sp.q_touchdown, why)) return fail(k, "touch-down: " + why);
    std::array<Eigen::Vector2d, 3> tri;
    int n = 0;
    for (int l = 0; l < kNumLegs; ++l) {
      if (l != sw) tri[n++] = s.feet[l].head<2>();
    }
    for (const Vector12d* q : {&sp.q_liftoff, &sp.q_touchdown}) {
      const Eigen::Vector3d c = CenterOfMass(m, d, sp.body.transform(), *q);
      if (TriangleMargin(c.head<2>(), tri[0], tri[1], tri[2]) < opt.com_margin - 1e-9) {
        return fail(k, "CoM closer than com_margin to the support triangle's edge");
      }
    }
    double zs = 0.0;
    for (int l = 0; l < kNumLegs; ++l) zs += (p.feet[l].z() + s.feet[l].z()) / 8.0;
    zs += opt.body.height;
    if (sp.body.xyz.z() > zs + 1e-12 || sp.body.xyz.z() < zs - opt.max_crouch - 1e-12) {
      return fail(k, "support pose height outside [height - max_crouch, height]");
    }
    // Body yaw: at most max_yaw_change from pose to pose (previous stance -> support pose ->
    // stance) and from stance to stance (spot_wbc's heading window).
    auto turn = [](const BodyPose& a, const BodyPose& b) {
      return std::abs(std::remainder(b.yaw - a.yaw, 2.0 * 3.14159265358979323846));
    };
    if (turn(p.body, sp.body) > opt.max_yaw_change + 1e-9) {
      return fail(k, "support pose turns the body more than max_yaw_change");
    }
    if (turn(sp.body, s.body) > opt.max_yaw_change + 1e-9) {
      return fail(k, "stance turns the body more than max_yaw_change from the support pose");
    }
    if (turn(p.body, s.body) > opt.max_yaw_change + 1e-9) {
      return fail(k, "consecutive stances' body yaws differ by more than max_yaw_change");
    }
    if (!shift_ok(p.feet, p.body, sp.body)) return fail(k, "body shift to the support pose");
    if (!shift_ok(s.feet, sp.body, s.body)) return fail(k, "body shift after touch-down");
  }
  if (next_front != plan_fronts.size()) {
    return ::testing::AssertionFailure() << "only " << next_front << " of " << plan_fronts.size()
                                         << " plan front steps executed";
  }
  return ::testing::AssertionSuccess();
}

}  // namespace spot_kinematics::test

// The swings clear the terrain along the whole leg (GaitTrajectoryOptions::swing_terrain_clearance).
#include <limits>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/inverse_kinematics.h>
#include <spot_kinematics/kinematics.h>
#include <spot_kinematics/leg_clearance.h>
#include <spot_kinematics/straight_plan.h>

#include "spot_control/gait_trajectory.h"
#include "test_util.h"

namespace spot_control {
namespace {

using spot_kinematics::Terrain;
using test::model;

spot_kinematics::Stone box(const char* name, double x0, double x1, double z) {
  spot_kinematics::Stone s;
  s.name = name;
  s.polygon = {{x0, -0.5}, {x1, -0.5}, {x1, 0.5}, {x0, 0.5}};
  s.z = z;
  return s;
}

/// A walk down a step: the start platform `drop` above the next stone, the gap `gap`, front
/// footholds `first` past the platform's edge and then every `step`.
struct StepDown {
  Terrain terrain;
  spot_kinematics::PairPlan plan;
};

StepDown MakeStepDown(double drop, double edge, double gap, double first, double step, int steps) {
  StepDown s;
  s.terrain.stones = {box("start", -1.5, edge, drop), box("low", edge + gap, 3.0, 0.0)};
  spot_kinematics::PlanStep p;
  p.left = Eigen::Vector3d(0.2, 0.17, drop);
  p.right = Eigen::Vector3d(0.2, -0.17, drop);
  p.left_stone = p.right_stone = "start";
  s.plan.status = "optimal";
  s.plan.steps.push_back(p);
  for (int i = 0; i < steps; ++i) {
    const double x = edge + first + (i / 2) * step;
    if (i % 2 == 0) {
      p.left = Eigen::Vector3d(x, 0.17, 0.0);
      p.left_stone = "low";
      p.moved = spot_kinematics::Side::kLeft;
    } else {
      p.right = Eigen::Vector3d(x, -0.17, 0.0);
      p.right_stone = "low";
      p.moved = spot_kinematics::Side::kRight;
    }
    s.plan.steps.push_back(p);
  }
  return s;
}

/// The smallest clearance of a swing leg over every swing of `traj` (sampled every knot): its
/// upper and lower leg and its foot sphere, where the foot is outside kSwingFootContactZone of
/// where the swing starts and ends.
double MinSwingClearance(const JointTrajectory& traj, const GaitTrajectoryOptions& o,
                         const Terrain& terrain, const spot_kinematics::LegShapes& shapes) {
  spot_kinematics::Data d(model());
  double m = 1.0;
  for (const PlannedFoothold& f : traj.footholds) {
    const int L = spot_kinematics::LegIndex(f.leg);
    const double t0 = f.touchdown_time - o.swing_duration, t1 = f.touchdown_time;
    auto centre = [&](double t) {
      const auto s = traj.sample(t);
      return spot_kinematics::FootPositions(model(), d, *s.base, s.q)[static_cast<std::size_t>(L)];
    };
    const Eigen::Vector3d c0 = centre(t0), c1 = centre(t1);
    for (double t = t0 + o.knot_dt; t < t1 - 0.5 * o.knot_dt; t += o.knot_dt) {
      const auto s = traj.sample(t);
      spot_kinematics::ForwardKinematics(model(), d, *s.base, s.q);
      const Eigen::Vector3d p = d.foot_position[static_cast<std::size_t>(L)];
      if ((p - c0).norm() < kSwingFootContactZone || (p - c1).norm() < kSwingFootContactZone) continue;
      const auto c = spot_kinematics::ComputeLegClearance(model(), d, shapes, f.leg, terrain);
      m = std::min({m, c.legs(), c.foot});
    }
  }
  return m;
}

/// A walk from the start platform at z = 0 across a gap onto a stone `rise` higher (rise < 0:
/// lower), front footholds `first` past that stone's edge, then every `step`.
StepDown StepOnto(double rise, double first) { return MakeStepDown(-rise, 0.3, 0.08, first + 0.08, 0.3, 6); }

// Stepping up 0.2 m onto a stone whose edge is 0.1 m before the footholds: with the plain
// profile (no terrain given) some swing leg comes within 0 m of a stone (touches it); with the
// terrain the lifts are raised until the whole swing leg (upper leg, lower leg, the foot away
// from its contact points) stays >= 1 cm clear at every knot of the trajectory as sampled, with
// every lift within swing_max_lift. (Raised lifts reach 1-2 cm here, not the 3 cm asked: the
// legs' configurations at lift-off and touch-down bound what a lift can do.)
TEST(SwingTerrainClearance, RaisedSwingsClearAHigherStone) {
  const auto shapes = spot_kinematics::LoadDefaultLegShapes(model());
  const StepDown s = StepOnto(0.2, 0.1);
  const auto g = spot_kinematics::BuildGait(model(), s.plan, s.terrain);
  ASSERT_TRUE(g.is_success()) << g.message;
  const GaitTrajectoryOptions o;
  GaitTrajectoryStats plain_stats, stats;
  const auto plain = TrajectoryFromGait(model(), g.stances, o, &plain_stats);
  const auto raised = TrajectoryFromGait(model(), g.stances, o, &stats, SwingTerrain{&s.terrain, &shapes});
  EXPECT_LT(MinSwingClearance(plain, o, s.terrain, shapes), 0.0);
  const double c = MinSwingClearance(raised, o, s.terrain, shapes);
  EXPECT_GE(c, 0.01);
  EXPECT_GT(stats.raised_swings, 0);
  EXPECT_EQ(plain_stats.raised_swings, 0);
  EXPECT_LE(stats.max_swing_lift, o.swing_max_lift + 1e-12);
  // The stats' clearance (searched on the swing path without rolling) counts only the stones
  // higher than each swing's lower end (kHigherStoneStep): at least the sampled clearance from
  // every stone, within the sampling's 1 cm.
  EXPECT_GE(stats.min_swing_clearance, c - 0.01);
  EXPECT_THROW((void)TrajectoryFromGait(model(), g.stances, o, nullptr, SwingTerrain{}),
               std::invalid_argument);
}

// A support pose that puts a stance leg in reach but beyond a joint limit (the body crouched and
// shifted sideways until some leg's IK reports kJointLimit): the reference clamps that leg at the limit
// instead of interpolating it in joint space between the phase's ends. Every knot inside the
// joint limits, and continuous: no joint of a stance leg moves more than 0.01 rad between 5 ms knots (the
// interpolation fallback jumped where the IK failed and succeeded again).
TEST(GaitTrajectoryIk, ALegBeyondAJointLimitIsClampedContinuously) {
  auto g = spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(2, 0.2),
                                      test::FlatKinematicsTerrain());
  ASSERT_TRUE(g.is_success()) << g.message;
  auto& st = g.stances[1];
  ASSERT_TRUE(st.support.has_value());
  const auto& prev = g.stances[0];
  // The smallest sideways shift of the crouched support pose at which a stance leg (lift-off
  // feet) is beyond a joint limit but in reach (crouched: the legs reach far sideways).
  double shift = 0.0;
  const double crouch = 0.2;
  for (double dy = 0.0; dy < 0.4 && shift == 0.0; dy += 0.002) {
    spot_kinematics::BodyPose b = st.support->body;
    b.xyz.y() += dy;
    b.xyz.z() -= crouch;
    const Eigen::Isometry3d inv = b.transform().inverse();
    for (int l = 0; l < spot_kinematics::kNumLegs; ++l) {
      if (l == spot_kinematics::LegIndex(*st.swing)) continue;
      const auto r = spot_kinematics::LegInverseKinematics(
          model(), spot_kinematics::kAllLegs[static_cast<std::size_t>(l)],
          inv * spot_kinematics::FootTargetFromContact(model(), prev.feet[static_cast<std::size_t>(l)]));
      if (r.status == spot_kinematics::IkStatus::kJointLimit) shift = dy + 0.004;
    }
  }
  ASSERT_GT(shift, 0.0) << "no sideways shift puts a leg beyond a joint limit";
  st.support->body.xyz.y() += shift;
  st.support->body.xyz.z() -= crouch;
  GaitTrajectoryOptions o;
  o.search_support = false;  // keep the shifted pose
  GaitTrajectoryStats stats;
  const JointTrajectory traj = TrajectoryFromGait(model(), g.stances, o, &stats);
  EXPECT_GT(stats.ik_clamped, 0);
  double largest_step = 0.0;
  for (std::size_t k = 0; k < traj.size(); ++k) {
    for (int j = 0; j < spot_kinematics::kNumJoints; ++j) {
      EXPECT_GE(traj.q[k](j), model().q_lower(j) - 1e-9) << "knot " << k << " joint " << j;
      EXPECT_LE(traj.q[k](j), model().q_upper(j) + 1e-9) << "knot " << k << " joint " << j;
    }
    for (int l = 0; k > 0 && l < spot_kinematics::kNumLegs; ++l) {
      const auto L = static_cast<std::size_t>(l);
      if (!traj.in_contact[k][L] || !traj.in_contact[k - 1][L]) continue;  // swinging
      largest_step = std::max(
          largest_step, (traj.q[k] - traj.q[k - 1]).segment<3>(3 * l).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(largest_step, 0.01);
}


/// The smallest clearance, over every knot of `traj`, of the upper and lower leg of every leg in
/// contact from every stone of `terrain` (the stone it stands on included).
double MinStanceLegClearance(const JointTrajectory& traj, const Terrain& terrain,
                             const spot_kinematics::LegShapes& shapes) {
  spot_kinematics::Data d(model());
  double m = 1.0;
  for (std::size_t k = 0; k < traj.size(); ++k) {
    spot_kinematics::ForwardKinematics(model(), d, traj.base[k], traj.q[k]);
    for (int l = 0; l < spot_kinematics::kNumLegs; ++l) {
      if (!traj.in_contact[k][static_cast<std::size_t>(l)]) continue;
      m = std::min(m, spot_kinematics::ComputeLegClearance(
                          model(), d, shapes, spot_kinematics::kAllLegs[static_cast<std::size_t>(l)],
                          terrain)
                          .legs());
    }
  }
  return m;
}

// Walking down a step (the start platform `drop` above the next stone, a gap of 8 cm), the front
// footholds 6-10 cm past the low stone's edge: a foot there has the higher platform 14-18 cm
// behind it, and a lower leg trails about 0.2 m behind and above its foot (heights family:
// the reference's stance legs reached 1.3-6.6 cm into such a stone, and runs ended with the
// lower leg on it). Without the terrain the support poses put some stance leg's lower leg into
// the platform (clearance < 0); with it (GaitTrajectoryOptions::support_stance_clearance, the
// pipeline's support margins) every leg in contact keeps its upper and lower leg >= 1 cm clear of
// every stone at every knot of the reference (the 3 cm asked is a target the search trades
// against the CoM and torque margins). Not every step-down is solved by the body pose alone:
// with the footholds 14-18 cm past the edge a hind leg stays 2-5 cm inside the platform
// (measured; the footholds would have to see it).
TEST(SupportStanceClearance, StanceLegsClearAHigherStoneBehindTheFeet) {
  const auto shapes = spot_kinematics::LoadDefaultLegShapes(model());
  GaitTrajectoryOptions o;
  o.support_com_margin = 0.08;  // spot_pipeline's DefaultPipelineGaitTrajectoryOptions
  o.support_torque_ratio = 0.7;
  for (const auto& [drop, first] : {std::pair{0.15, 0.06}, std::pair{0.15, 0.10}, std::pair{0.2, 0.06}}) {
    SCOPED_TRACE("drop " + std::to_string(drop) + " m, footholds " + std::to_string(first) +
                 " m past the edge");
    const StepDown s = MakeStepDown(drop, 0.3, 0.08, first + 0.08, 0.3, 6);
    const auto g = spot_kinematics::BuildGait(model(), s.plan, s.terrain);
    ASSERT_TRUE(g.is_success()) << g.message;
    const auto plain = TrajectoryFromGait(model(), g.stances, o);
    GaitTrajectoryStats stats;
    const auto with = TrajectoryFromGait(model(), g.stances, o, &stats, SwingTerrain{&s.terrain, &shapes});
    EXPECT_LT(MinStanceLegClearance(plain, s.terrain, shapes), 0.0);
    EXPECT_GE(MinStanceLegClearance(with, s.terrain, shapes), 0.01);
    EXPECT_GE(stats.min_support_stance_clearance, 0.01);
    // Off (0): the searched poses are those without the terrain.
    GaitTrajectoryOptions off = o;
    off.support_stance_clearance = 0.0;
    off.swing_terrain_clearance = 0.0;
    const auto without = TrajectoryFromGait(model(), g.stances, off, nullptr, SwingTerrain{&s.terrain, &shapes});
    ASSERT_EQ(without.size(), plain.size());
    for (std::size_t k = 0; k < plain.size(); k += 97) {
      EXPECT_LT((without.q[k] - plain.q[k]).cwiseAbs().maxCoeff(), 1e-12) << "knot " << k;
    }
  }
}

// On flat ground no stone is higher than a foothold: the terrain changes no support pose and
// raises no swing (support_stance_clearance and swing_terrain_clearance count higher stones
// only), so the reference is the one without the terrain, knot for knot.
TEST(SupportStanceClearance, FlatGroundReferenceUnchanged) {
  const auto shapes = spot_kinematics::LoadDefaultLegShapes(model());
  const StepDown s = MakeStepDown(0.0, 0.3, 0.08, 0.16, 0.3, 6);
  const auto g = spot_kinematics::BuildGait(model(), s.plan, s.terrain);
  ASSERT_TRUE(g.is_success()) << g.message;
  const GaitTrajectoryOptions o;
  GaitTrajectoryStats stats;
  const auto plain = TrajectoryFromGait(model(), g.stances, o);
  const auto with = TrajectoryFromGait(model(), g.stances, o, &stats, SwingTerrain{&s.terrain, &shapes});
  ASSERT_EQ(with.size(), plain.size());
  for (std::size_t k = 0; k < plain.size(); ++k) {
    ASSERT_LT((with.q[k] - plain.q[k]).cwiseAbs().maxCoeff(), 1e-12) << "knot " << k;
  }
  EXPECT_EQ(stats.raised_swings, 0);
  EXPECT_EQ(stats.min_support_stance_clearance, std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace spot_control

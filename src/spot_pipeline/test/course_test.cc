// Issue 16, deliverable 3: the crawl gait on a course that turns (terrain_io's L course, the one
// `spot_pipeline --course L` walks), planned as the pipeline plans it.
#include <cmath>
#include <set>
#include <utility>

#include <gtest/gtest.h>
#include <footstep_planner/planner.h>
#include <terrain_io/terrain.h>
#include <terrain_io/terrain_family.h>

#include "spot_pipeline/pair_plan.h"
#include "spot_pipeline/pipeline.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The built-in L course (spot_pipeline --course L: seed kBuiltInSeed), planned as RunPipeline
/// plans it: on the stones shrunk by plan_shrink, the preferred limits then the robot envelope,
/// the lr margin along the centreline.
constexpr std::uint64_t kBuiltInSeed = 9;

struct CourseGait {
  terrain_io::Terrain plan_terrain;
  spot_kinematics::PairPlan plan;
  spot_kinematics::Terrain kterrain;
  spot_kinematics::GaitResult gait;
};

CourseGait BuildCourseGait(std::uint64_t seed, bool with_centerline) {
  const spot_pipeline::PipelineOptions o;
  CourseGait c;
  c.plan_terrain = terrain_io::ShrinkTerrain(
      terrain_io::GenerateCourseTerrain({terrain_io::CourseShape::kL, seed}), o.plan_shrink);
  footstep_planner::FootstepPlan plan;
  for (footstep_planner::PlannerOptions p : {o.planner, *o.planner_envelope}) {
    p.course = c.plan_terrain.centerline;
    plan = footstep_planner::PlanFootsteps(c.plan_terrain, p);
    if (plan.is_success()) break;
  }
  EXPECT_TRUE(plan.is_success()) << plan.message;
  if (!plan.is_success()) return c;
  c.plan = spot_pipeline::ToPairPlan(plan, c.plan_terrain);
  c.kterrain = spot_kinematics::FromTerrainIo(c.plan_terrain);
  if (!with_centerline) c.kterrain.centerline.clear();
  c.gait = spot_kinematics::BuildGait(spot_kinematics::LoadDefaultModel(), c.plan, c.kterrain,
                                      spot_pipeline::DefaultPipelineGaitOptions());
  return c;
}

double Heading(const std::vector<Eigen::Vector2d>& centerline, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = terrain_io::CenterlineDirection(centerline, p);
  return std::atan2(d.y(), d.x());
}

TEST(Course, GaitOnTheLCourseKeepsEveryFootOnItsStoneAndTurnsWithTheCourse) {
  const CourseGait c = BuildCourseGait(kBuiltInSeed, true);
  ASSERT_TRUE(c.gait.is_success()) << c.gait.message;
  ASSERT_GE(c.gait.stances.size(), 10u);
  // Every foot of every stance on a stone of the terrain planned on, at its height.
  EXPECT_NO_THROW(spot_kinematics::CheckGaitOnTerrain(c.gait.stances, c.kterrain));
  // The hind feet step only into the front feet's footholds (or stay where they started).
  std::set<std::pair<double, double>> front;
  for (const auto& s : c.plan.steps) {
    front.insert({s.left.x(), s.left.y()});
    front.insert({s.right.x(), s.right.y()});
  }
  const auto& first = c.gait.stances.front().feet;
  for (std::size_t k = 1; k < c.gait.stances.size(); ++k) {
    for (spot_kinematics::Leg leg : {spot_kinematics::Leg::kRearLeft, spot_kinematics::Leg::kRearRight}) {
      const Eigen::Vector3d& f = c.gait.stances[k].feet[spot_kinematics::LegIndex(leg)];
      const bool start = f == first[spot_kinematics::LegIndex(leg)];
      EXPECT_TRUE(start || front.count({f.x(), f.y()}) == 1)
          << "stance " << k << " " << spot_kinematics::LegName(leg) << " at (" << f.x() << ", " << f.y()
          << ") is not a front foothold";
    }
  }
  // The body heading follows the turn: it starts along the course's +x (within 0.15 rad; the
  // plan's overall heading twisted it by 0.74 rad before), ends along its +y (within 0.3 rad),
  // and never leaves the course heading at the body by more than 0.6 rad (the body is a chord
  // of the turn: the hind feet are 0.6 m behind the front ones).
  const auto& stances = c.gait.stances;
  EXPECT_LT(std::abs(stances.front().body.yaw), 0.15);
  EXPECT_LT(std::abs(std::remainder(stances.back().body.yaw - kPi / 2, 2 * kPi)), 0.3)
      << stances.back().body.yaw;
  double worst = 0.0;
  for (const auto& s : stances) {
    const double course = Heading(c.plan_terrain.centerline, s.body.xyz.head<2>());
    worst = std::max(worst, std::abs(std::remainder(s.body.yaw - course, 2 * kPi)));
    if (s.support) {
      const double sc = Heading(c.plan_terrain.centerline, s.support->body.xyz.head<2>());
      worst = std::max(worst, std::abs(std::remainder(s.support->body.yaw - sc, 2 * kPi)));
    }
  }
  EXPECT_LT(worst, 0.6);
}

TEST(Course, WithoutTheCenterlineTheStartStanceIsTwistedAcrossTheTurn) {
  // The same plan without the centreline: the start's hind feet go behind along the plan's overall
  // heading (first to last front-foot midpoint, 45 deg on an L), so the start stance is twisted:
  // what the centreline fixes.
  const CourseGait c = BuildCourseGait(kBuiltInSeed, false);
  ASSERT_FALSE(c.gait.stances.empty()) << c.gait.message;
  EXPECT_GT(std::abs(c.gait.stances.front().body.yaw), 0.4);
}

}  // namespace

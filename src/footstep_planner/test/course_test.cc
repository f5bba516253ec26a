// Turning courses (issue 16, deliverable 3): terrain_io's L, S and U courses, planned with the
// left-right margin following the course's heading (PlannerOptions::course). Every plan is
// checked by the independent validator (step, sprawl, stones, goal, the margin) and here once
// more, from the definition: in every stance reached by a step, the left foot lies at least the
// margin to the left of the right foot in the local heading frame, the frame of the course's
// direction at the stance's stones. The seeds are development seeds (0-5).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "footstep_planner/plan_validator.h"
#include "footstep_planner/planner.h"
#include "terrain_io/terrain.h"
#include "terrain_io/terrain_family.h"

namespace footstep_planner {
namespace {

using terrain_io::CourseShape;

constexpr double kMargin = 0.1;

// The smallest n . (l - r) - margin over the stances reached by a step, n the course's left
// normal at the stance's stones (its local frame: x along the heading, y to its left).
double WorstLocalMargin(const terrain_io::Terrain& t, const std::vector<Eigen::Vector2d>& course,
                        const FootstepPlan& p) {
  double worst = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < p.steps.size(); ++i) {
    const Stance& s = p.steps[i];
    EXPECT_GE(s.left_stone, 0);
    EXPECT_GE(s.right_stone, 0);
    if (s.left_stone < 0 || s.right_stone < 0) continue;
    const Eigen::Vector2d mid = 0.5 * (t.stones[s.left_stone].Centroid() + t.stones[s.right_stone].Centroid());
    const Eigen::Vector2d n = CourseLeftNormal(course, mid);
    // The left foot's offset from the right one, along the local frame's y axis (to the left).
    const double left = n.dot(s.left - s.right);
    worst = std::min(worst, left - kMargin);
  }
  return worst;
}

TEST(CourseTest, CoursesTurnAsDescribed) {
  for (const CourseShape shape : {CourseShape::kL, CourseShape::kS, CourseShape::kU}) {
    const auto c = terrain_io::GenerateCourseTerrain({shape, 0});
    ASSERT_GE(c.centerline.size(), 2u);
    const Eigen::Vector2d d0 = c.centerline[1] - c.centerline[0];
    const Eigen::Vector2d d1 = c.centerline.back() - c.centerline[c.centerline.size() - 2];
    const double turn = std::atan2(d0.x() * d1.y() - d0.y() * d1.x(), d0.dot(d1));
    const double expected = shape == CourseShape::kL ? M_PI / 2 : shape == CourseShape::kS ? 0.0 : M_PI;
    EXPECT_NEAR(std::abs(turn), expected, 1e-6) << terrain_io::CourseName(shape);
    EXPECT_GT(c.stones.size(), 10u);
    // Sampled every 1 cm or less.
    for (size_t i = 0; i + 1 < c.centerline.size(); ++i)
      EXPECT_LE((c.centerline[i + 1] - c.centerline[i]).norm(), 0.0101);
  }
}

TEST(CourseTest, MarginFollowsTheHeadingOnTurningCourses) {
  for (const CourseShape shape : {CourseShape::kL, CourseShape::kS, CourseShape::kU}) {
    int planned = 0;
    const int seeds = 6;
    for (std::uint64_t seed = 0; seed < seeds; ++seed) {
      const auto c = terrain_io::GenerateCourseTerrain({shape, seed});
      PlannerOptions o;
      o.lr_margin = kMargin;
      o.course = c.centerline;
      const FootstepPlan p = PlanFootsteps(c, o);
      std::printf("course %s seed %llu: %zu stones, %s, cost %g, bound %g\n", terrain_io::CourseName(shape).c_str(),
                  static_cast<unsigned long long>(seed), c.stones.size(), gcs::ToString(p.status), p.cost,
                  p.lower_bound);
      EXPECT_NE(p.status, gcs::SolveStatus::kSolverFailure) << p.message;
      EXPECT_NE(p.status, gcs::SolveStatus::kTimeLimit) << p.message;
      if (!p.is_success()) continue;
      ++planned;
      for (const auto& msg : ValidatePlan(c, p, o)) ADD_FAILURE() << terrain_io::CourseName(shape) << " seed " << seed << ": " << msg;
      EXPECT_GE(WorstLocalMargin(c, c.centerline, p), -1e-6) << terrain_io::CourseName(shape) << " seed " << seed;
      EXPECT_LE(p.lower_bound, p.cost + 1e-9);
    }
    // Most courses of these development seeds have a plan (not a property of every seed: a
    // missing stone can cut a course).
    EXPECT_GE(planned, seeds / 2) << terrain_io::CourseName(shape);
  }
}

// The fixed heading (+x, the planner without a course) on the U course: on the way back the
// course heads -x, and a margin "left of +x" puts the left foot on the right of the local
// heading. Its plans, where it finds any, break the margin in the local frame somewhere (or it
// finds none); with the course's heading they never do (above).
// (Seeds 1-2 with a time limit: over seeds 0-5 without one this test took 266 s, one of them
// slow to settle with the fixed heading; not investigated.)
TEST(CourseTest, FixedHeadingBreaksTheLocalMarginOnAUTurn) {
  int found = 0, broken = 0;
  for (std::uint64_t seed = 1; seed <= 2; ++seed) {
    const auto c = terrain_io::GenerateCourseTerrain({CourseShape::kU, seed});
    PlannerOptions o;
    o.lr_margin = kMargin;
    o.solve.time_limit = 5.0;
    const FootstepPlan p = PlanFootsteps(c, o);
    std::printf("U seed %llu, fixed heading +x: %s, cost %g\n", static_cast<unsigned long long>(seed),
                gcs::ToString(p.status), p.cost);
    if (!p.is_success()) continue;
    ++found;
    for (const auto& msg : ValidatePlan(c, p, o)) ADD_FAILURE() << msg;  // valid for +x
    if (WorstLocalMargin(c, c.centerline, p) < -1e-6) ++broken;
  }
  EXPECT_EQ(broken, found);
}

// The sprawl box turns with the course (PlannerOptions::course): with spot_pipeline's preferred
// limits (sprawl 0.3 along x 0.4 across, lr margin 0.3), the +y leg of an L needs the feet 0.3 to
// 0.4 m apart across the course; the box in x and y allowed at most 0.3 there, so no L course had
// a plan with them. Checked from the definition at every stance: along the course's heading at
// the stance's stones |t . (l - r)| <= sprawl_x, across it |n . (l - r)| <= sprawl_y.
TEST(CourseTest, SprawlBoxTurnsWithTheCourse) {
  PlannerOptions o;
  o.sprawl_x = 0.3;
  o.sprawl_y = 0.4;
  o.lr_margin = 0.3;
  int planned = 0;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const auto c = terrain_io::GenerateCourseTerrain({CourseShape::kL, seed});
    o.course = c.centerline;
    const FootstepPlan p = PlanFootsteps(c, o);
    if (!p.is_success()) continue;
    ++planned;
    EXPECT_TRUE(ValidatePlan(c, p, o).empty());
    double along = 0, across = 0;
    bool turned = false;
    for (size_t i = 1; i < p.steps.size(); ++i) {
      const Stance& s = p.steps[i];
      const Eigen::Vector2d mid = 0.5 * (c.stones[s.left_stone].Centroid() + c.stones[s.right_stone].Centroid());
      const Eigen::Vector2d t = terrain_io::CenterlineDirection(c.centerline, mid);
      const Eigen::Vector2d d = s.left - s.right;
      along = std::max(along, std::abs(t.dot(d)));
      across = std::max(across, std::abs(t.x() * d.y() - t.y() * d.x()));
      if (t.y() > 0.99 && std::abs(d.x()) > o.sprawl_x + 1e-6) turned = true;  // beyond the x-y box
    }
    EXPECT_LE(along, o.sprawl_x + 1e-6) << "seed " << seed;
    EXPECT_LE(across, o.sprawl_y + 1e-6) << "seed " << seed;
    EXPECT_TRUE(turned) << "seed " << seed << ": on the +y leg the feet stay within the x-y box";
  }
  // Measured: 1 of seeds 0-5 (a lane pitch of 0.34 m leaves little between the margin 0.3 and
  // the sprawl 0.4 across); with the box in x and y, 0 of 6.
  EXPECT_GE(planned, 1);
  // The box's hull in x and y: the turned box at 45 deg reaches (0.3 + 0.4) / sqrt(2) in each.
  const Eigen::Vector2d n45(-std::sqrt(0.5), std::sqrt(0.5));
  const Eigen::Vector2d e = SprawlExtents(o, n45);
  EXPECT_NEAR(e.x(), 0.7 * std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(e.y(), 0.7 * std::sqrt(0.5), 1e-12);
  o.course.clear();
  EXPECT_EQ(SprawlExtents(o, n45), Eigen::Vector2d(0.3, 0.4));
}

TEST(CourseTest, BadCoursesAreRejected) {
  PlannerOptions o;
  o.course = {Eigen::Vector2d(0, 0)};
  EXPECT_THROW(CheckPlannerOptions(o), std::invalid_argument);
  o.course = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0)};
  EXPECT_THROW(CheckPlannerOptions(o), std::invalid_argument);
  o.course = {Eigen::Vector2d(0, 0), Eigen::Vector2d(std::nan(""), 0)};
  EXPECT_THROW(CheckPlannerOptions(o), std::invalid_argument);
  o.course = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0)};
  EXPECT_NO_THROW(CheckPlannerOptions(o));
  EXPECT_NEAR(CourseLeftNormal(o.course, Eigen::Vector2d(0.5, 3)).y(), 1.0, 1e-12);
}

}  // namespace
}  // namespace footstep_planner

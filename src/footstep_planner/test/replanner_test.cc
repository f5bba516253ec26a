// Replanner: plans after one-stone edits (moves and removals) warm-started from the kept graph
// and the last plan, against PlanFootsteps from scratch on the edited terrain.
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "footstep_planner/plan_validator.h"
#include "footstep_planner/planner.h"
#include "footstep_planner/replanner.h"
#include "terrain_io/terrain_error.h"
#include "terrain_io/terrain_family.h"

namespace footstep_planner {
namespace {

using terrain_io::Stone;
using terrain_io::Terrain;

// The stone turned by `angle` about its centroid and moved by (dx, dy).
Stone Moved(const Stone& s, double dx, double dy, double angle) {
  const Eigen::Vector2d c = s.Centroid();
  const Eigen::Rotation2Dd r(angle);
  std::vector<Eigen::Vector2d> poly;
  for (const auto& v : s.vertices()) poly.push_back(c + r * (v - c) + Eigen::Vector2d(dx, dy));
  return Stone(s.name(), poly, s.z());
}

// Indices of the grid stones (not the start and goal platforms).
std::vector<int> GridStones(const Terrain& t) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(t.stones.size()); ++i)
    if (t.stones[i].name() != "start" && t.stones[i].name() != "goal") out.push_back(i);
  return out;
}

// Randomized edits on development seeds of every family: after each one-stone edit (half of
// them on a stone of the last plan, so its path is gone; moves up to 0.12 m and 0.3 rad, or
// removals) the re-plan has the status of a plan from scratch on the edited terrain, the same
// certified cost (step counts: exactly, tolerance 1e-6), a lower bound never above that optimum,
// and passes the independent validator on the edited terrain.
TEST(ReplannerTest, ReplanAfterOneStoneEditEqualsPlanFromScratch) {
  int compared = 0, path_kept = 0, path_gone = 0, infeasible = 0, edited_not_rebuilt = 0;
  for (const auto family : terrain_io::AllFamilies()) {
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      const Terrain t0 = terrain_io::GenerateFamilyTerrain({family, seed, 0, 0});
      const PlannerOptions o;
      Replanner rp(t0, o);
      FootstepPlan last = rp.Plan();
      EXPECT_TRUE(rp.last_stats().from_scratch);
      const FootstepPlan first = PlanFootsteps(t0, o);
      ASSERT_EQ(last.status, first.status) << last.message;
      std::mt19937 rng(static_cast<unsigned>(100 * seed + static_cast<int>(family)));
      for (int edit = 0; edit < 5; ++edit) {
        const Terrain& t = rp.terrain();
        std::vector<int> grid = GridStones(t);
        if (grid.size() < 2) break;
        int index = grid[rng() % grid.size()];
        if (last.is_success() && last.steps.size() > 2 && rng() % 2 == 0) {
          const Stance& s = last.steps[1 + rng() % (last.steps.size() - 2)];
          const int stone = rng() % 2 == 0 ? s.left_stone : s.right_stone;
          if (t.stones[stone].name() != "start" && t.stones[stone].name() != "goal") index = stone;
        }
        const std::string what = FamilyName(family) + " seed " + std::to_string(seed) + " edit " +
                                 std::to_string(edit) + " stone " + t.stones[index].name();
        if (rng() % 3 == 0) {
          rp.RemoveStone(index);
        } else {
          std::uniform_real_distribution<double> d(-0.12, 0.12), a(-0.3, 0.3);
          rp.MoveStone(index, Moved(t.stones[index], d(rng), d(rng), a(rng)));
        }
        const FootstepPlan p = rp.Plan();
        const ReplanStats& st = rp.last_stats();
        if (!st.from_scratch) ++edited_not_rebuilt;
        const FootstepPlan s = PlanFootsteps(rp.terrain(), o);
        ASSERT_EQ(p.is_success(), s.is_success()) << what << ": " << p.message << " / " << s.message;
        if (!s.is_success()) {
          EXPECT_EQ(p.status, gcs::SolveStatus::kInfeasible) << what << ": " << p.message;
          EXPECT_EQ(s.status, gcs::SolveStatus::kInfeasible) << what << ": " << s.message;
          ++infeasible;
        } else {
          ASSERT_EQ(s.status, gcs::SolveStatus::kOptimal) << what << ": " << s.message;
          EXPECT_EQ(p.status, gcs::SolveStatus::kOptimal) << what << ": " << p.message;
          EXPECT_NEAR(p.cost, s.cost, 1e-6) << what;
          EXPECT_LE(p.lower_bound, s.cost + 1e-6) << what;
          for (const auto& msg : ValidatePlan(rp.terrain(), p, o)) ADD_FAILURE() << what << ": " << msg;
          ++compared;
          if (st.warm_start_used == 2) ++path_kept;
          else if (st.warm_start_used == 1) ++path_gone;
        }
        last = p;
      }
    }
  }
  std::printf("%d re-plans compared, %d kept the last path, %d re-searched it, %d infeasible, %d "
              "by editing the graph\n", compared, path_kept, path_gone, infeasible, edited_not_rebuilt);
  // The cases that matter occurred.
  EXPECT_GE(compared, 40);
  EXPECT_GE(path_kept, 5);
  EXPECT_GE(path_gone, 5);
  EXPECT_GE(edited_not_rebuilt, 40);
}

// An edit that would leave a start foot off every stone is refused and changes nothing; an edit
// of a start stone that keeps the feet on it rebuilds the graph, with the same plan as from
// scratch.
TEST(ReplannerTest, StartStoneEditsRebuildAndInvalidEditsChangeNothing) {
  const Terrain t0 = terrain_io::GenerateFamilyTerrain({terrain_io::TerrainFamily::kField, 4, 0, 0});
  const PlannerOptions o;
  Replanner rp(t0, o);
  const FootstepPlan p0 = rp.Plan();
  ASSERT_TRUE(p0.is_success()) << p0.message;
  int start = -1;
  for (int i = 0; i < static_cast<int>(t0.stones.size()); ++i)
    if (t0.stones[i].name() == "start") start = i;
  ASSERT_GE(start, 0);
  EXPECT_THROW(rp.MoveStone(start, Moved(t0.stones[start], 5.0, 0.0, 0.0)), terrain_io::TerrainError);
  EXPECT_THROW(rp.RemoveStone(start), terrain_io::TerrainError);
  EXPECT_THROW(rp.RemoveStone(static_cast<int>(t0.stones.size())), std::out_of_range);
  EXPECT_EQ(rp.terrain().stones.size(), t0.stones.size());
  const FootstepPlan p1 = rp.Plan();
  EXPECT_EQ(rp.last_stats().edits, 0);
  EXPECT_EQ(rp.last_stats().warm_start_used, 2);  // nothing changed: the last path and bound
  ASSERT_TRUE(p1.is_success());
  EXPECT_NEAR(p1.cost, p0.cost, 1e-9);
  // Turn the start platform a little about its centre: the feet stay on it.
  rp.MoveStone(start, Moved(t0.stones[start], 0.01, 0.0, 0.02));
  const FootstepPlan p2 = rp.Plan();
  EXPECT_TRUE(rp.last_stats().from_scratch);
  const FootstepPlan s2 = PlanFootsteps(rp.terrain(), o);
  ASSERT_EQ(p2.status, s2.status) << p2.message;
  if (s2.is_success()) {
    EXPECT_NEAR(p2.cost, s2.cost, 1e-6);
  }
}

}  // namespace
}  // namespace footstep_planner

// Plans on stones extracted from an OctoMap have the same number of steps as plans on the
// original terrain (shrunk by the same safety margin): the check of the OctoMap issue that needs
// the planner, so it lives here (terrain_io cannot depend on footstep_planner).
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "footstep_planner/plan_validator.h"
#include "footstep_planner/planner.h"
#include "terrain_io/octomap_io.h"
#include "terrain_io/stone_extraction.h"
#include "terrain_io/terrain_generator.h"

namespace footstep_planner {
namespace {

using terrain_io::Terrain;

TEST(OctomapTerrainTest, ExtractedFieldsPlanWithTheSameNumberOfSteps) {
  const double margin = 0.06;
  for (const auto& [seed, heights] : {std::pair{2, 0.1}, {5, 0.0}, {9, 0.08}}) {
    terrain_io::GridTerrainOptions go;
    go.rows = 3;
    go.cols = 6;
    go.stone_size = 0.36;  // pitch 0.39 m: within the 0.4 m step even with the margin's gaps
    go.gap = 0.03;
    go.max_rotation_deg = 10;
    go.max_height = heights;
    go.seed = static_cast<std::uint64_t>(seed);
    const Terrain source = terrain_io::GenerateGridTerrain(go);
    // Start and goal as scripts/demo_octomap: both feet near the centre of the middle stone of
    // column 0, the goal over the last column.
    const Eigen::Vector2d centre = source.stones[source.FindStone(source.start.left)].Centroid();
    Terrain original = source;
    original.start.left = centre + Eigen::Vector2d(0, 0.05);
    original.start.right = centre + Eigen::Vector2d(0, -0.05);
    const auto box = source.BoundingBox();
    const double x0 = box.max.x() - go.stone_size;
    original.goal = {{x0, box.min.y()}, {box.max.x(), box.min.y()}, {box.max.x(), box.max.y()}, {x0, box.max.y()}};
    const Terrain shrunk = terrain_io::ShrinkTerrain(original, margin);

    const std::string path = (std::filesystem::temp_directory_path() /
                              ("octomap_terrain_test_" + std::to_string(::getpid()) + "_" + std::to_string(seed) + ".bt"))
                                 .string();
    terrain_io::OctomapWriteOptions wo;
    wo.resolution = 0.02;
    (void)terrain_io::WriteStonesOctomap(source.stones, wo, path);
    const auto map = terrain_io::ReadOctomapHeightMap(path);
    std::remove(path.c_str());
    terrain_io::StoneExtractionOptions eo;
    eo.margin = margin;
    const auto extraction = terrain_io::ExtractStones(map.height_map, eo, path);
    Terrain extracted;
    extracted.stones = extraction.stones;
    extracted.start = original.start;
    extracted.goal = original.goal;
    ASSERT_GE(extracted.FindStone(extracted.start.left), 0) << "seed " << seed;
    ASSERT_GE(extracted.FindStone(extracted.start.right), 0) << "seed " << seed;

    PlannerOptions o;
    const FootstepPlan a = PlanFootsteps(shrunk, o);
    const FootstepPlan b = PlanFootsteps(extracted, o);
    ASSERT_TRUE(a.is_success()) << "seed " << seed << ": " << a.message;
    ASSERT_TRUE(b.is_success()) << "seed " << seed << ": " << b.message;
    EXPECT_EQ(a.status, gcs::SolveStatus::kOptimal) << "seed " << seed;
    EXPECT_EQ(b.status, gcs::SolveStatus::kOptimal) << "seed " << seed;
    EXPECT_TRUE(ValidatePlan(extracted, b, o).empty()) << "seed " << seed;
    EXPECT_EQ(a.steps.size(), b.steps.size())
        << "seed " << seed << ": " << shrunk.stones.size() << " shrunk stones vs " << extracted.stones.size()
        << " extracted";
  }
}

}  // namespace
}  // namespace footstep_planner

// The crawl reference the gait tracker follows, on terrains the crawl's settings were not tuned
// on (held-out family seeds 1000+; the defaults were chosen on seeds 0-3): at every knot at
// least three feet are down, and while a foot swings the CoM of the reference configuration is
// inside the triangle of the three stance feet with margin; while all four are down, inside
// their hull. The pipeline is stopped before the simulation (the reference is the property).
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <spot_control/gait_trajectory.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/gait.h>
#include <spot_kinematics/kinematics.h>
#include <spot_kinematics/model.h>
#include <spot_sim/sim_io.h>
#include <terrain_io/terrain_family.h>

#include "spot_pipeline/pipeline.h"

namespace fs = std::filesystem;

namespace {

struct ReferenceCheck {
  int knots = 0, swing_knots = 0;
  int min_feet_down = 4;
  double min_swing_margin = 1e9;  // m, CoM in the stance triangle, over swing knots
  double min_stance_margin = 1e9; // m, CoM in the four feet's hull (lower bound), over the rest
  int bulged_swings = 0;
};

ReferenceCheck CheckCrawlReference(terrain_io::TerrainFamily family, std::uint64_t seed,
                                   const spot_pipeline::PipelineOptions& o) {
  terrain_io::TerrainFamilyOptions fo;
  fo.family = family;
  fo.seed = seed;
  const terrain_io::Terrain terrain = terrain_io::GenerateFamilyTerrain(fo);
  const fs::path dir = fs::path(SPOT_PIPELINE_TEST_OUT) /
                       ("crawl_reference_" + terrain_io::FamilyName(family) + std::to_string(seed));
  fs::remove_all(dir);
  const auto r = spot_pipeline::RunPipeline(terrain, o, dir.string(),
                                            [](const spot_pipeline::ProgressEvent& e) {
    if (e.kind == spot_pipeline::ProgressEvent::Kind::kStageStarted && e.stage == "trajectory") {
      throw std::runtime_error("stop before the reference");
    }
  });
  EXPECT_EQ(r.stage("gait")->status, spot_pipeline::StageStatus::kOk) << r.failure;
  ReferenceCheck c;
  if (r.stage("gait")->status != spot_pipeline::StageStatus::kOk) return c;
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
  const auto stances = spot_kinematics::LoadGait((dir / "gait.json").string(), &model);
  spot_control::GaitTrajectoryStats stats;
  const spot_control::JointTrajectory traj =
      spot_control::TrajectoryFromGait(model, stances, o.gait_trajectory, &stats);
  c.bulged_swings = stats.bulged_swings;
  spot_kinematics::Data data(model);
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const auto& contact = traj.in_contact[i];
    const auto& feet = spot_kinematics::FootPositions(model, data, traj.base[i], traj.q[i]);
    const Eigen::Vector2d com =
        spot_kinematics::CenterOfMass(model, data, traj.base[i], traj.q[i]).head<2>();
    std::array<Eigen::Vector2d, 3> tri;
    int down = 0;
    for (int l = 0; l < 4; ++l) {
      if (contact[static_cast<std::size_t>(l)] && down < 3) tri[static_cast<std::size_t>(down)] = feet[static_cast<std::size_t>(l)].head<2>();
      down += contact[static_cast<std::size_t>(l)] ? 1 : 0;
    }
    ++c.knots;
    c.min_feet_down = std::min(c.min_feet_down, down);
    if (down == 3) {
      ++c.swing_knots;
      c.min_swing_margin = std::min(c.min_swing_margin,
                                    spot_kinematics::TriangleMargin(com, tri[0], tri[1], tri[2]));
    } else if (down == 4) {
      std::array<Eigen::Vector3d, 4> f4;
      for (int l = 0; l < 4; ++l) f4[static_cast<std::size_t>(l)] = feet[static_cast<std::size_t>(l)];
      // InsideConvexHull with a tolerance -m: the largest m it accepts is the hull margin.
      double lo = -0.5, hi = 0.5;
      for (int it = 0; it < 30; ++it) {
        const double m = 0.5 * (lo + hi);
        (spot_kinematics::InsideConvexHull(com, f4, -m) ? lo : hi) = m;
      }
      c.min_stance_margin = std::min(c.min_stance_margin, lo);
    }
  }
  return c;
}

// Held-out seeds of two families whose stones put the feet near the body's midline.
TEST(CrawlReference, ThreeFeetDownAndTheCoMInsideTheSupportWithMargin) {
  for (const auto& [family, seed] :
       {std::pair{terrain_io::TerrainFamily::kNarrow, std::uint64_t{1001}},
        std::pair{terrain_io::TerrainFamily::kSymmetric, std::uint64_t{1002}}}) {
    const spot_pipeline::PipelineOptions defaults;
    const ReferenceCheck c = CheckCrawlReference(family, seed, defaults);
    SCOPED_TRACE(terrain_io::FamilyName(family) + " seed " + std::to_string(seed));
    ASSERT_GT(c.knots, 1000);
    EXPECT_GT(c.swing_knots, 100);
    EXPECT_GE(c.min_feet_down, 3);
    // The pipeline asks 0.08 m of the support poses, maximin against reach and torque
    // (support_torque_ratio 0.7), and 0.04 m of the gait's own poses; the search may give up
    // CoM margin for torque headroom: measured minima >= 0.025 (narrow 1001) and 0.019 m
    // (symmetric 1002; 0.027 with support_torque_ratio 0.85). A swing over a CoM within 1.5 cm
    // of the support triangle's edge is what tipped the crawl over (docs/benchmarks_spot_sim.md).
    EXPECT_GE(c.min_swing_margin, 0.015) << "knots " << c.knots;
    EXPECT_GE(c.min_stance_margin, 0.0);
  }
}

}  // namespace

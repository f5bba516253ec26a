#pragma once
/// @file
/// @brief The plan file (JSON) and the plan picture (SVG).
///
/// Plan file (other tools read it; the keys are fixed):
/// {"status": "optimal"|"feasible", "cost": c, "lower_bound": lb, "gap": g,
///  "steps": [{"left": [x, y], "right": [x, y], "left_stone": "name", "right_stone": "name",
///             "moved": null|"left"|"right"}, ...],
///  "stats": {"vertices": n, "edges": m, "build_ms": t, "relaxation_ms": t, "rounding_ms": t,
///            "total_ms": t, "paths_tried": k, ...}}

#include <string>

#include "footstep_planner/footstep_plan.h"
#include "footstep_planner/planner_options.h"
#include "terrain_io/terrain.h"

namespace footstep_planner {

std::string PlanToJson(const FootstepPlan& plan, const terrain_io::Terrain& terrain,
                       const PlannerOptions& options);
// The plan file's one reader is spot_kinematics::ParsePlan / LoadPlan (the robot side reads
// plans; it validates them against their terrain).

/// Stones, start and goal, left feet red and right feet blue, numbered in order (paper Fig. 1).
/// Stone names are XML-escaped (spot_io::EscapeXml): the file is well-formed SVG whatever the
/// names hold.
std::string PlanToSvg(const FootstepPlan& plan, const terrain_io::Terrain& terrain);

/// spot_io::WriteFileAtomically() (kept for spot_pipeline, which calls it; new code calls
/// spot_io directly).
/// @throws spot_io::IoError (a std::runtime_error) naming the file on failure.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace footstep_planner

#pragma once
/// @file
/// Files of spot_sim: writing sim.csv and summary.json
/// (formats in docs/formats.md), atomic writes.

#include <string>
#include <vector>

#include <spot_kinematics/gait.h>

#include <spot_control/gait_trajectory.h>
#include <spot_control/tracker.h>

#include "spot_sim/runner.h"
#include "spot_sim/sim_options.h"

namespace spot_sim {

// Reading gait files: spot_kinematics::ParseGait / LoadGait (the one gait reader; it checks
// the joint names against the model), and spot_kinematics::CheckGaitOnTerrain.

/// sim.csv: header + one row per RunResult::log entry.
[[nodiscard]] std::string LogToCsv(const RunResult& result, const spot_kinematics::Model& model);

/// Everything that describes a run, for summary.json.
struct RunSummaryInput {
  std::string gait_file, terrain_file;
  int stances = 0;
  /// "gait" (spot_control::TrajectoryFromGait: the gait_trajectory fields below apply) or
  /// "wbc" (spot_wbc's trajectory: they do not, and are not written).
  std::string reference = "gait";
  spot_control::GaitTrajectoryOptions gait_trajectory;
  spot_control::GaitTrajectoryStats gait_trajectory_stats;
  spot_control::TrackerOptions tracker;  ///< the controller that ran
};
[[nodiscard]] std::string SummaryToJson(const RunResult& result, const SimOptions& sim,
                                        const RunOptions& run, const RunSummaryInput& input,
                                        const spot_kinematics::Model& model);

}  // namespace spot_sim

#pragma once
/// @file
/// Files of spot_sim: reading gait.json (spot_gait's output), writing sim.csv and summary.json
/// (formats in docs/formats.md), atomic writes.

#include <stdexcept>
#include <string>
#include <vector>

#include <spot_kinematics/gait.h>

#include <spot_control/gait_trajectory.h>
#include <spot_control/tracker.h>

#include "spot_sim/runner.h"
#include "spot_sim/sim_options.h"

namespace spot_sim {

/// Malformed input file; the message names the file and the JSON field.
class SimInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses spot_gait's JSON: stances[] with feet, swing, body, q, com and support (body,
/// q_liftoff, q_touchdown, com_liftoff, com_touchdown, margin). "joint_names", if present, must
/// equal the model's q order. A gait whose "status" is not "ok" is rejected (it is partial).
/// @throws SimInputError.
[[nodiscard]] std::vector<spot_kinematics::Stance> parseGaitJson(
    const std::string& text, const spot_kinematics::Model& model,
    const std::string& file_name_for_errors = "<gait>");
[[nodiscard]] std::vector<spot_kinematics::Stance> loadGaitFile(const std::string& path,
                                                                const spot_kinematics::Model& model);

/// sim.csv: header + one row per RunResult::log entry.
[[nodiscard]] std::string logToCsv(const RunResult& result, const spot_kinematics::Model& model);

/// Everything that describes a run, for summary.json.
struct RunSummaryInput {
  std::string gait_file, terrain_file;
  int stances = 0;
  /// "gait" (spot_control::trajectoryFromGait: the gait_trajectory fields below apply) or
  /// "wbc" (spot_wbc's trajectory: they do not, and are not written).
  std::string reference = "gait";
  spot_control::GaitTrajectoryOptions gait_trajectory;
  spot_control::GaitTrajectoryStats gait_trajectory_stats;
  spot_control::TrackerOptions tracker;  ///< the controller that ran
};
[[nodiscard]] std::string summaryToJson(const RunResult& result, const SimOptions& sim,
                                        const RunOptions& run, const RunSummaryInput& input,
                                        const spot_kinematics::Model& model);

}  // namespace spot_sim

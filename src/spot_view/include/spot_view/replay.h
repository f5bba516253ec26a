#pragma once
/// @file
/// The replay of a run: one self-contained HTML file (DIR/replay.html) that shows the run in
/// 3-D (stones, plan, Spot from the URDF animated from the log, the reference as a ghost, CoM,
/// support polygon, contact forces), a timeline and plots linked to it. The page inlines the
/// viewer bundle (three.js + urdf-loader, built by esbuild at build time), the URDF and the
/// run's data; it needs no network and opens from file://.
///
/// The run folder (what spot_pipeline and spot_sim write, docs/formats.md):
///  - sim.csv       the 100 Hz log (required columns: t, x, y, z, qw, qx, qy, qz, roll, pitch,
///                  yaw, the 12 joints, contact_<leg>, tau_<joint>, foot_<leg>_{x,y,z},
///                  force_<leg>_{x,y,z}; optional: ref_{x,y,z,qw,qx,qy,qz}, ref_<joint>
///                  (the ghost), com_{x,y,z} (CoM and its margin))
///  - summary.json  the outcome (status, fall_time, failure_time, failure_reason, footholds,
///                  torque_limit_ratio, options/world/pit_floor_z)
///  - terrain.json  the stones the robot walked on (terrain_io's format)
///  - plan.json     optional: the footstep plan, numbered as plan.svg

#include <cstddef>
#include <stdexcept>
#include <string>

namespace spot_view {

/// A run folder that cannot be shown: a file missing, unreadable or malformed. what() is
/// "<file>: <field>: <problem>"; file() is the path, field() the JSON path or CSV column/line.
class ReplayInputError : public std::runtime_error {
 public:
  ReplayInputError(std::string file, std::string field, const std::string& problem);
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& field() const { return field_; }

 private:
  std::string file_;
  std::string field_;
};

struct ReplayOptions {
  /// The robot's URDF. Empty (default): spot_kinematics' installed spot.urdf.
  std::string urdf_path;
  /// The viewer bundle (spot_view.js). Empty (default): the installed one
  /// (share/spot_view/spot_view.js), else the one in the build folder.
  std::string bundle_path;
  /// The page's title. Empty (default): "Spot replay: <run folder>".
  std::string title;
  /// Largest sim.csv accepted, bytes (default 256 MiB: about 30 min of log at 100 Hz).
  std::size_t max_log_bytes = std::size_t{256} << 20;
};

struct ReplayResult {
  std::string path;            ///< the replay file written (DIR/replay.html)
  std::size_t bytes = 0;       ///< its size
  std::size_t log_rows = 0;    ///< samples of the log (each plot has as many)
  std::size_t log_columns = 0; ///< columns inlined
  double t0 = 0.0, t1 = 0.0;   ///< log time span, s
  bool has_reference = false;  ///< ref_* columns: the ghost is shown
  bool has_com = false;        ///< com_* columns: CoM and its margin are shown
  bool has_plan = false;       ///< plan.json: the numbered footholds are shown
};

/// Builds the page of the run in run_dir (nothing is written).
/// @throws ReplayInputError if a file of the run folder is missing or malformed (file and
///   field named); spot_io::IoError if the URDF or the bundle cannot be read.
[[nodiscard]] std::string BuildReplayHtml(const std::string& run_dir, const ReplayOptions& options = {},
                                          ReplayResult* result = nullptr);

/// BuildReplayHtml() written atomically to run_dir/replay.html (spot_io's writer: on any
/// failure the file is absent or as it was).
/// @throws ReplayInputError as BuildReplayHtml(); spot_io::IoError if the file cannot be
///   written.
ReplayResult WriteReplay(const std::string& run_dir, const ReplayOptions& options = {});

/// The installed bundle's path (share/spot_view/spot_view.js under the install prefix), or
/// the build folder's if the installed one does not exist.
[[nodiscard]] std::string DefaultBundlePath();

}  // namespace spot_view

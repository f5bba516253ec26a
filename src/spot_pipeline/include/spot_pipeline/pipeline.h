#pragma once
/// @file
/// The whole pipeline in one process: terrain -> GCS footstep plan (footstep_planner) -> crawl
/// gait (spot_kinematics) -> reference trajectory (spot_wbc's whole-body trajectory, or
/// spot_sim's trajectory straight from the gait) -> Bullet simulation (spot_sim), with the files
/// of every stage written into one directory.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <footstep_planner/planner_options.h>
#include <spot_io/run_folder.h>
#include <spot_kinematics/gait.h>
#include <spot_control/gait_trajectory.h>
#include <spot_control/tracker.h>
#include <spot_sim/runner.h>
#include <spot_sim/sim_options.h>
#include <spot_wbc/wbc_options.h>
#include <terrain_io/terrain.h>

namespace spot_pipeline {

/// Bad options (the message names the option); thrown before anything is written.
class PipelineInputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The preferred limits: spot_kinematics/README.md "Planner options for the pipeline": step 0.4,
/// sprawl-x 0.3, sprawl-y 0.4, lr-margin 0.3 heading +x (no meeting/crossing front feet,
/// reachable swings with margin: 0 of 10 000 random plans fail; every other field is
/// footstep_planner's default). Too narrow for most unseen terrains (113 of 120 runs of the
/// robustness bench had no plan), hence RobotEnvelopePlannerOptions() as the fallback.
[[nodiscard]] footstep_planner::PlannerOptions RecommendedPlannerOptions();

/// The envelope derived from what Spot's legs and the crawl realize (docs/planner_envelope.md):
/// step 0.4, sprawl-x 0.5, sprawl-y 0.5, lr-margin 0.15 heading +x, the rest as
/// RecommendedPlannerOptions().
[[nodiscard]] footstep_planner::PlannerOptions RobotEnvelopePlannerOptions();

/// spot_wbc's defaults with the planning friction mu = 0.5: the WBC's pyramid |f_x|, |f_y| <=
/// mu f_z reaches sqrt(2) mu = 0.71 on its diagonals, inside the simulator's cone of 0.8.
[[nodiscard]] spot_wbc::WbcOptions DefaultPipelineWbcOptions();

/// spot_kinematics' GaitOptions with the CoM kept 0.04 m (not 0.02) inside every support
/// triangle. Measured (docs/benchmarks_spot_sim.md, issue 12): on development seeds 0-3 of the
/// five families (18 terrains with a plan, nominal) the gait tracker arrived on 1 with 0.02 /
/// 0.05 (support_com_margin) and on 6 with 0.04 / 0.08; held-out seeds 1000-1009: 3 -> 15 of
/// 50 with the torque ratio below (docs/benchmarks_spot_sim.md); most falls with the smaller margins
/// tipped over the diagonal of the two loaded feet while the third stance foot unloaded.
/// preferred_com_margins {0.07, 0.055}: the whole gait is built with the CoM 7 cm (else 5.5 cm)
/// inside every support triangle when the plan allows it, 4 cm only when neither builds. The
/// 4 cm gaits swung with the CoM 2-3 cm inside the support triangle in the simulator where
/// they tipped (the reference 3 cm; the stance feet roll and the body lags); development seeds
/// 3000-3009 of field, narrow, wide, symmetric: 19 -> 25 of 32 simulated terrains arrived
/// (docs/benchmarks_spot_sim.md, issue 12).
[[nodiscard]] spot_kinematics::GaitOptions DefaultPipelineGaitOptions();

/// spot_control's GaitTrajectoryOptions with support_com_margin 0.08 m (not 0.05),
/// support_torque_ratio 0.7 (not 0.85), swing_terrain_clearance 0.03 m and
/// support_stance_clearance 0.03 m (--swing-terrain-clearance, --support-stance-clearance; both
/// count only the stones higher than a foothold, so they change nothing on terrain without
/// height steps; heights development seeds 0-9: 1 -> 3 of 10 arrived): see
/// DefaultPipelineGaitOptions(). The torque ratio:
/// development seeds 0-3, 7 of 18 simulated terrains arrived with 0.7, 6 with 0.85 (field:
/// some joint at its torque limit 0.9 % of the time instead of 6.5 %, median largest slip 19
/// instead of 97 mm); a loaded hind leg's hip_y at its 45 N m limit was one way the crawl fell.
[[nodiscard]] spot_control::GaitTrajectoryOptions DefaultPipelineGaitTrajectoryOptions();

/// Every default documented; the defaults are those of each package's CLI pipeline.
struct PipelineOptions {
  /// Footstep planner, preferred limits: RecommendedPlannerOptions() (step 0.4, sprawl 0.3 x
  /// 0.4, lr_margin 0.3, heading +x). On a terrain with a centreline (a course that turns,
  /// terrain_io::Terrain::centerline) the lr margin follows the course (PlannerOptions::course
  /// set to the centreline here and in planner_envelope, unless they give a course already),
  /// and the gait places its start along the course (spot_kinematics::Terrain::centerline).
  footstep_planner::PlannerOptions planner = RecommendedPlannerOptions();
  /// If set and `planner` finds no plan, the plan stage plans again with these limits (default:
  /// RobotEnvelopePlannerOptions(), the robot's whole envelope, docs/planner_envelope.md). Why
  /// two: within the preferred limits the crawl has margin (the default terrain arrives with
  /// them and falls at 27 s with the envelope's plan, measured), but they find no plan on most
  /// family terrains; the envelope plans on every family terrain that the robot's limits allow.
  /// PipelineResult::plan_envelope says which one planned. nullopt: `planner` only.
  std::optional<footstep_planner::PlannerOptions> planner_envelope = RobotEnvelopePlannerOptions();
  /// m: the plan and the gait are made on the stones shrunk by this (terrain_io::ShrinkTerrain,
  /// the paper's conservative terrain, Fig. 3b); the simulation runs on the stones themselves.
  /// The planner's footholds may lie near stone edges, where a WBC-tracked stance foot slid off
  /// (default terrain: front-left 6 mm inside an edge, Spot fell at 22 s; with 0.03 it arrives,
  /// measured). The success benchmarks use 0.05. 0: plan on the stones as they are.
  double plan_shrink = 0.03;
  /// Crawl gait: DefaultPipelineGaitOptions() (spot_kinematics' defaults, body height 0.45 m,
  /// with the CoM margin 0.04 m and the preferred margins 0.07, 0.055 m).
  spot_kinematics::GaitOptions gait = DefaultPipelineGaitOptions();
  /// "gait" (default): the reference from the gait (no WBC; seconds instead of ~1.5 s per step).
  /// "wbc": spot_wbc's per-step whole-body trajectory, resampled at `wbc_rate_hz`, is tracked.
  /// The default is the tracker with the better measured arrival since the controller sees only
  /// the robot's sensors (issue 11): gait arrives on the default terrain and on 26 of 120 runs of
  /// the robustness bench, wbc falls on the default terrain and arrives on 0 of 120
  /// (docs/benchmarks_spot_sim.md).
  std::string tracker = "gait";
  /// spot_wbc's defaults (10 knots, 1.5 s per step, partial Hessian, warm start) with the
  /// planning mu 0.5 (DefaultPipelineWbcOptions: the pyramid inside the simulator's cone).
  spot_wbc::WbcOptions wbc = DefaultPipelineWbcOptions();
  /// JointTrajectoryFromWbc's hold_last_forces (see there). Off since spot_wbc integrates the
  /// forces exactly (issue 12): knot N-1's forces act, and holding knot N-2's would break the
  /// reference's Newton law over the last interval. (It was on with forward Euler.)
  bool wbc_hold_last_forces = false;
  double wbc_rate_hz = 1000.0;  ///< dense resampling of the WBC trajectory (spot_wbc CLI default)
  /// Reference from the gait (tracker "gait"): DefaultPipelineGaitTrajectoryOptions()
  /// (spot_control's defaults with support_com_margin 0.08 m, support_torque_ratio 0.7).
  spot_control::GaitTrajectoryOptions gait_trajectory = DefaultPipelineGaitTrajectoryOptions();
  /// The controller (spot_control's tracker: Kp 2000, Kd 100, 1 kHz, feed-forward, posture
  /// feedback on the estimated pose, the state estimator).
  spot_control::TrackerOptions control;
  /// The simulated robot: spot_sim's defaults (Bullet world, cone friction mu 0.8, servo,
  /// sensors with their noise, no perturbation).
  spot_sim::SimOptions sim;
  /// m: terrain error. The planner (and the gait, the WBC) get every stone moved horizontally by
  /// a random offset of length <= terrain_error (uniform in the disc, seeded by
  /// terrain_error_seed); the simulation runs on the stones as given. 0: no error.
  double terrain_error = 0.0;
  unsigned long terrain_error_seed = 1;
  /// N: one lateral push (spot_sim::RandomLateralPush) at a random time of the walk (chosen
  /// once the trajectory's duration is known), for random_push_duration s. 0: none. Pushes at
  /// given times go in sim.perturbation.pushes.
  double random_push_force = 0.0;
  double random_push_duration = 0.2;
  unsigned long random_push_seed = 1;
  /// Runner (settling, fall limits, landing metrics); goal_polygon and on_progress are set by
  /// RunPipeline (the terrain's goal; progress through the callback).
  spot_sim::RunOptions run;
  std::string urdf_path;  ///< empty: spot_kinematics::DefaultUrdfPath() (also for the simulator)
  /// Written into summary.json as the terrain's source (a file name).
  std::string terrain_source = "<built-in default terrain>";
};

/// The terrain the planner believes under terrain error: every stone moved horizontally by a
/// random offset of length <= max_offset (uniform in the disc; the same seed, the same offsets).
[[nodiscard]] terrain_io::Terrain WithTerrainError(const terrain_io::Terrain& terrain,
                                                   double max_offset, unsigned long seed);

/// "" or the first crawl option (gait com_margin, max_crouch; gait reference support_com_margin,
/// swing_height, swing_duration, shift_duration, pre_swing_hold, zmp_excursion, swing_clearance,
/// swing_max_bulge, swing_terrain_clearance, swing_max_lift) outside its
/// documented range, support_torque_ratio too (crawl_cli.h: the CLI flags and their ranges).
[[nodiscard]] std::string CheckCrawlOptionRanges(const PipelineOptions& options);

/// Throws PipelineInputError naming the first bad option (tracker, planner, WBC, rate, sim).
void CheckPipelineOptions(const PipelineOptions& options);

enum class StageStatus { kNotRun, kOk, kFailed };
[[nodiscard]] const char* ToString(StageStatus status);

/// The stages, in order: "plan", "gait", "trajectory" ("wbc" or "gait reference"), "sim".
struct StageResult {
  std::string name;
  StageStatus status = StageStatus::kNotRun;
  double ms = 0.0;        ///< wall time of the stage (its file writes included)
  std::string message;    ///< one line: what it produced, or why it failed
};

struct PipelineResult {
  std::vector<StageResult> stages;  ///< plan, gait, trajectory, sim (kNotRun after a failure)
  /// The first failed stage's name and reason; empty if Spot arrived.
  std::string failed_stage, failure;
  std::vector<std::string> files;   ///< files written, in order (full paths)
  double total_ms = 0.0;
  /// An exception inside a stage (a bug, or a resource that failed): its text; the failed
  /// stage's message is "internal error: <text>" and summary.json's status "internal_error".
  std::string internal_error;
  /// RunPipelineInFolder: where the previous run in the output folder went ("<out>.prev"), or
  /// empty (there was none).
  std::string previous_run;

  // plan
  std::string plan_status;          ///< gcs status: optimal, feasible, infeasible, ...
  /// "preferred" (PipelineOptions::planner) or "robot" (planner_envelope, after no plan).
  std::string plan_envelope = "preferred";
  /// The plan's lr margin followed a course (PlannerOptions::course: the terrain's centreline
  /// or the options' own), not the fixed heading.
  bool plan_follows_course = false;
  int plan_steps = 0;               ///< footsteps (plan steps after the start)
  double plan_cost = 0.0, plan_lower_bound = 0.0, plan_gap = 0.0;
  std::vector<std::string> plan_violations;  ///< footstep_planner::ValidatePlan (empty = valid)
  // gait
  int gait_stances = 0;
  std::string gait_message;         ///< BuildGait's reason on failure
  double gait_com_margin = 0.0;     ///< m, the CoM margin the gait was built with (GaitResult)
  // trajectory
  std::string tracker;              ///< "wbc" | "gait"
  int wbc_steps = 0, wbc_converged = 0, wbc_failed = 0;
  int first_failed_wbc_step = -1;   ///< 0-based step index
  double trajectory_duration = 0.0; ///< s of reference
  int trajectory_knots = 0;
  // sim
  bool sim_ran = false;
  std::string sim_status;           ///< "arrived" | "fell" | "failed" (spot_sim::RunStatus)
  bool arrived = false, fell = false;
  std::optional<double> fall_time, failure_time;  ///< trajectory time (s)
  std::string sim_failure_reason;
  double sim_time = 0.0;            ///< s simulated (settling included)
  double real_time_factor = 0.0;    ///< wall clock
  double real_time_factor_cpu = 0.0;
  double forward_speed = 0.0;       ///< m/s (spot_sim::RunResult::forward_speed)
  double torque_limit_fraction = 0.0, max_friction_ratio = 0.0;
  double median_slip = 0.0, max_slip = 0.0, time_two_or_fewer_feet = 0.0;
  double estimator_max_position_error = 0.0, estimator_final_position_error = 0.0;
  int footholds_measured = 0;
  double median_landing_error = 0.0, max_landing_error = 0.0;  ///< m (0 if none measured)

  [[nodiscard]] bool success() const { return arrived; }
  [[nodiscard]] const StageResult* stage(const std::string& name) const;
};

/// What the progress callback is told.
struct ProgressEvent {
  enum class Kind {
    kStageStarted,   ///< stage = the stage about to run
    kStageFinished,  ///< result = its StageResult
    kDetail,         ///< text = one line of a running stage (a WBC step, sim progress)
  };
  Kind kind = Kind::kDetail;
  std::string stage;
  std::string text;
  const StageResult* result = nullptr;
};
using ProgressCallback = std::function<void(const ProgressEvent&)>;

/// Runs every stage in order and stops at the first that fails (the result says which and why).
/// Files in out_dir (created if missing), each written atomically (spot_io): plan.json,
/// plan.svg (when a plan exists), gait.json, gait.svg (also a partial gait on failure: its
/// "error" names step, foot, reason), traj.json (tracker "wbc", only when every step converged,
/// as spot_wbc's CLI), sim.csv and summary.json, always: spot_sim's summary (docs/formats.md)
/// with a "pipeline" object added (stages, timings, key numbers, options), or, when the
/// simulation did not run, {"status": "failed", "success": false, "failure_reason":
/// "<stage>: <reason>", "pipeline": {...}}; after an exception inside a stage (an internal
/// error) the same with status "internal_error" (result.internal_error holds the text).
/// @throws PipelineInputError for bad options (nothing written); spot_io::IoError when a file
///   cannot be written (full disk; then no summary either).
[[nodiscard]] PipelineResult RunPipeline(const terrain_io::Terrain& terrain,
                                         const PipelineOptions& options,
                                         const std::string& out_dir,
                                         const ProgressCallback& progress = {});

/// RunPipeline() with the output folder as one unit (spot_io::RunFolder, the CLI's way): the
/// run is written into a staging folder beside `out` and moved into place when it ends (failed
/// stages and internal errors included: their summary.json says what happened); a previous run
/// in `out` is kept as "<out>.prev"; a second run on the same `out` is refused while one runs;
/// after a crash or kill -9, `out` still holds the previous run, whole. result.files name the
/// files in `out`.
/// @throws PipelineInputError for bad options; spot_io::IoError if `out` is locked by another
///   run, is not a run folder (a non-empty folder without summary.json, a file), or a file
///   cannot be written (full disk): in every case `out` is as it was.
[[nodiscard]] PipelineResult RunPipelineInFolder(
    const terrain_io::Terrain& terrain, const PipelineOptions& options, const std::string& out,
    const ProgressCallback& progress = {}, const spot_io::RunFolderOptions& folder_options = {});

}  // namespace spot_pipeline

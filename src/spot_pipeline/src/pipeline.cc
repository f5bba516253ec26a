#include "spot_pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include <footstep_planner/plan_file.h>
#include <footstep_planner/plan_validator.h>
#include <footstep_planner/planner.h>
#include <spot_kinematics/model.h>
#include <spot_sim/sim_io.h>
#include <spot_sim/benchmark_field.h>
#include <spot_sim/cli_options.h>
#include <spot_sim/simulator.h>
#include <spot_view/replay.h>
#include <spot_io/option_range.h>
#include <spot_wbc/gait_input.h>
#include <spot_wbc/trajectory.h>
#include <terrain_io/terrain.h>
#include <terrain_io/terrain_error.h>
#include <terrain_io/terrain_file.h>
#include <spot_io/file.h>
#include <spot_io/run_folder.h>
#include <spot_io/stats.h>

#include "spot_pipeline/wbc_to_sim.h"

namespace spot_pipeline {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

footstep_planner::PlannerOptions RecommendedPlannerOptions() {
  footstep_planner::PlannerOptions o;
  o.step = 0.4;
  o.sprawl_x = 0.3;
  o.sprawl_y = 0.4;
  o.lr_margin = 0.3;
  o.heading = footstep_planner::Heading::kPlusX;
  return o;
}

footstep_planner::PlannerOptions RobotEnvelopePlannerOptions() {
  footstep_planner::PlannerOptions o = RecommendedPlannerOptions();
  o.step = 0.4;
  o.sprawl_x = 0.5;
  o.sprawl_y = 0.5;
  o.lr_margin = 0.15;
  return o;
}

spot_wbc::WbcOptions DefaultPipelineWbcOptions() {
  spot_wbc::WbcOptions w;
  w.mu = 0.5;
  return w;
}

const char* ToString(StageStatus status) {
  switch (status) {
    case StageStatus::kNotRun: return "not_run";
    case StageStatus::kOk: return "ok";
    case StageStatus::kFailed: return "failed";
  }
  return "?";
}

terrain_io::Terrain WithTerrainError(const terrain_io::Terrain& terrain, double max_offset,
                                     unsigned long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  terrain_io::Terrain out = terrain;
  out.stones.clear();
  for (const terrain_io::Stone& s : terrain.stones) {
    const double r = max_offset * std::sqrt(u(rng)), a = 6.283185307179586 * u(rng);
    const Eigen::Vector2d d(r * std::cos(a), r * std::sin(a));
    std::vector<Eigen::Vector2d> v = s.vertices();
    for (auto& p : v) p += d;
    out.stones.emplace_back(s.name(), v, s.z());
  }
  return out;
}

const StageResult* PipelineResult::stage(const std::string& name) const {
  for (const StageResult& s : stages) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

spot_kinematics::GaitOptions DefaultPipelineGaitOptions() {
  spot_kinematics::GaitOptions g;
  g.com_margin = 0.04;
  // The whole gait with the CoM 7 cm, else 5.5 cm, inside every support triangle where the plan
  // allows it (GaitOptions::preferred_com_margins; docs/benchmarks_spot_sim.md, issue 12).
  g.preferred_com_margins = {0.07, 0.055};
  return g;
}

spot_control::GaitTrajectoryOptions DefaultPipelineGaitTrajectoryOptions() {
  spot_control::GaitTrajectoryOptions g;
  g.support_com_margin = 0.08;
  g.support_torque_ratio = 0.7;
  // Swing lifts raised until the swing leg clears the stones higher than the swing's lower end
  // by 3 cm (GaitTrajectoryOptions::swing_terrain_clearance, kHigherStoneStep), and the support
  // poses keep the legs 3 cm from the stones higher than their feet (support_stance_clearance,
  // GaitTrajectoryOptions' default): both change nothing on terrain without height steps (the
  // field, narrow, wide and symmetric families). Counting every stone, the raise lifted 20-25
  // swings on the flat held-out field for nothing (0 of 10 arrived instead of 2); heights
  // development seeds 0-9: 1 -> 3 of 10 arrived with both (2 with the support poses alone)
  // (docs/benchmarks_spot_sim.md, issue 12).
  g.swing_terrain_clearance = 0.03;
  return g;
}

std::string CheckCrawlOptionRanges(const PipelineOptions& o) {
  for (double m : o.gait.preferred_com_margins) {
    const std::string problem = spot_io::CheckOptionRange(
        {"gait: preferred_com_margins (--preferred-com-margins)", m, 0, 1, "m"});
    if (!problem.empty()) return problem;
  }
  return spot_io::CheckOptionRanges({
      {"gait: com_margin (--com-margin)", o.gait.com_margin, 0, 1, "m"},
      {"gait: max_crouch (--max-crouch)", o.gait.max_crouch, 0, 0.15, "m"},
      {"gait reference: support_com_margin (--support-com-margin)",
       o.gait_trajectory.support_com_margin, 0, 0.2, "m"},
      {"gait reference: support_torque_ratio (--support-torque-ratio)",
       o.gait_trajectory.support_torque_ratio, 0.1, 1},
      {"gait reference: swing_height (--swing-height)", o.gait_trajectory.swing_height, 0.01, 0.3, "m"},
      {"gait reference: swing_duration (--swing-duration)", o.gait_trajectory.swing_duration, 0.1, 5, "s"},
      {"gait reference: shift_duration (--shift-duration)", o.gait_trajectory.shift_duration, 0.1, 5, "s"},
      {"gait reference: pre_swing_hold (--pre-swing-hold)", o.gait_trajectory.pre_swing_hold, 0, 5, "s"},
      {"gait reference: zmp_excursion (--zmp-excursion)", o.gait_trajectory.zmp_excursion, 0, 0.2, "m"},
      {"gait reference: swing_clearance (--swing-clearance)", o.gait_trajectory.swing_clearance, 0, 0.5, "m"},
      {"gait reference: swing_max_bulge (--swing-max-bulge)", o.gait_trajectory.swing_max_bulge, 0, 0.15, "m"},
      {"gait reference: swing_terrain_clearance (--swing-terrain-clearance)",
       o.gait_trajectory.swing_terrain_clearance, 0, 0.1, "m"},
      {"gait reference: swing_max_lift (--swing-max-lift)", o.gait_trajectory.swing_max_lift, 0.01, 0.4, "m"},
      {"gait reference: support_stance_clearance (--support-stance-clearance)",
       o.gait_trajectory.support_stance_clearance, 0, 0.1, "m"},
  });
}

void CheckPipelineOptions(const PipelineOptions& o) {
  auto bad = [](const std::string& what) { throw PipelineInputError(what); };
  if (o.tracker != "wbc" && o.tracker != "gait") {
    bad("tracker must be \"wbc\" or \"gait\", got \"" + o.tracker + "\"");
  }
  // The documented ranges (README, spot_pipeline --help): every number finite and in range
  // before any work.
  {
    const std::string problem = spot_io::CheckOptionRanges({
        {"plan_shrink (--plan-shrink)", o.plan_shrink, 0, 0.5, "m"},
        {"terrain_error (--terrain-error)", o.terrain_error, 0, 1, "m"},
        {"random push force (--random-push)", o.random_push_force, -1e4, 1e4, "N"},
        {"random push duration (--random-push-duration)", o.random_push_duration, 0, 100, "s", true},
    });
    if (!problem.empty()) bad(problem);
  }
  try {
    footstep_planner::CheckPlannerOptions(o.planner);
  } catch (const std::invalid_argument& e) {
    bad(std::string("planner: ") + e.what());
  }
  if (o.planner_envelope) {
    try {
      footstep_planner::CheckPlannerOptions(*o.planner_envelope);
    } catch (const std::invalid_argument& e) {
      bad(std::string("planner envelope: ") + e.what());
    }
  }
  if (!(o.gait.body.height > 0) || !(o.gait.com_margin >= 0)) {
    bad("gait: body height must be > 0 and com_margin >= 0");
  }
  {
    const std::string problem = CheckCrawlOptionRanges(o);
    if (!problem.empty()) bad(problem);
  }
  {
    // As spot_wbc's CLI.
    const std::string problem = spot_io::CheckOptionRanges({
        {"wbc: knots (--knots)", double(o.wbc.knots), 4, 50},
        {"wbc: duration (--duration)", o.wbc.duration, 0, 10, "s", true},
        {"wbc: mu (--mu)", o.wbc.mu, 0, 10},
        {"wbc: com_margin", o.wbc.com_margin, 0, 0.2, "m"},
        {"wbc: torque_limit_ratio (--torque-limit)", o.wbc.torque_limit_ratio, 0, 10},
        {"wbc: rate", o.wbc_rate_hz, 0, 1e4, "Hz", true},
    });
    if (!problem.empty()) bad(problem);
  }
  {
    const std::string problem = spot_sim::CheckTrackerCliOptions(o.control);
    if (!problem.empty()) bad("control: " + problem);
  }
  {
    // The robot's ranges, as the CLI's ApplySimCliOptions checks them, for callers of the library.
    std::string problem = spot_sim::CheckSimOptionRanges(o.sim);
    if (problem.empty()) problem = spot_io::CheckOptionRange({"settle time", o.run.settle_time, 0, 60, "s"});
    if (!problem.empty()) bad("sim: " + problem);
  }
  if (!(o.sim.world.time_step > 0)) bad("sim: time_step must be > 0");
}

namespace {

double MsSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

json OptionalNumber(const std::optional<double>& x) { return x ? json(*x) : json(nullptr); }

json PipelineJson(const PipelineResult& r, const PipelineOptions& o) {
  json stages = json::array();
  for (const StageResult& s : r.stages) {
    stages.push_back({{"name", s.name}, {"status", ToString(s.status)}, {"ms", s.ms},
                      {"message", s.message}});
  }
  json j;
  j["tracker"] = o.tracker;
  j["arrived"] = r.arrived;
  j["failed_stage"] = r.failed_stage.empty() ? json(nullptr) : json(r.failed_stage);
  j["failure"] = r.failure.empty() ? json(nullptr) : json(r.failure);
  j["total_ms"] = r.total_ms;
  j["stages"] = stages;
  j["plan"] = {{"status", r.plan_status}, {"steps", r.plan_steps}, {"cost", r.plan_cost},
               {"lower_bound", r.plan_lower_bound}, {"gap", r.plan_gap},
               {"violations", r.plan_violations}, {"envelope", r.plan_envelope},
               {"follows_course", r.plan_follows_course}};
  j["gait"] = {{"stances", r.gait_stances},
               {"com_margin", r.gait_com_margin},
               {"message", r.gait_message.empty() ? json(nullptr) : json(r.gait_message)}};
  j["trajectory"] = {{"tracker", r.tracker}, {"wbc_steps", r.wbc_steps},
                     {"wbc_converged", r.wbc_converged}, {"wbc_failed", r.wbc_failed},
                     {"first_failed_wbc_step", r.first_failed_wbc_step < 0
                                                   ? json(nullptr) : json(r.first_failed_wbc_step)},
                     {"duration", r.trajectory_duration}, {"knots", r.trajectory_knots}};
  j["sim"] = {{"ran", r.sim_ran}, {"status", r.sim_ran ? json(r.sim_status) : json(nullptr)},
              {"arrived", r.arrived}, {"fell", r.fell}, {"fall_time", OptionalNumber(r.fall_time)},
              {"failure_time", OptionalNumber(r.failure_time)},
              {"failure_reason", r.sim_failure_reason.empty() ? json(nullptr) : json(r.sim_failure_reason)},
              {"sim_time", r.sim_time}, {"real_time_factor", r.real_time_factor},
              {"real_time_factor_wall", r.real_time_factor},
              {"real_time_factor_cpu", r.real_time_factor_cpu},
              {"forward_speed", r.forward_speed},
              {"torque_limit_fraction", r.torque_limit_fraction},
              {"max_friction_ratio", r.max_friction_ratio},
              {"median_slip", r.median_slip}, {"max_slip", r.max_slip},
              {"time_two_or_fewer_feet", r.time_two_or_fewer_feet},
              {"estimator_max_position_error", r.estimator_max_position_error},
              {"estimator_final_position_error", r.estimator_final_position_error},
              {"footholds_measured", r.footholds_measured},
              {"median_landing_error", r.median_landing_error},
              {"max_landing_error", r.max_landing_error}};
  j["options"] = {
      {"terrain", o.terrain_source},
      {"plan_shrink", o.plan_shrink},
      {"planner", {{"step", o.planner.step}, {"sprawl_x", o.planner.sprawl_x},
                   {"sprawl_y", o.planner.sprawl_y},
                   {"lr_margin", o.planner.lr_margin ? json(*o.planner.lr_margin) : json(nullptr)},
                   {"heading", footstep_planner::ToString(o.planner.heading)},
                   {"time_limit", std::isfinite(o.planner.solve.time_limit)
                                      ? json(o.planner.solve.time_limit) : json(nullptr)}}},
      {"gait", {{"height", o.gait.body.height}, {"com_margin", o.gait.com_margin},
                {"preferred_com_margins", o.gait.preferred_com_margins},
                {"max_crouch", o.gait.max_crouch}}},
      {"gait_reference", {{"support_com_margin", o.gait_trajectory.support_com_margin},
                          {"support_torque_ratio", o.gait_trajectory.support_torque_ratio},
                          {"swing_height", o.gait_trajectory.swing_height},
                          {"swing_duration", o.gait_trajectory.swing_duration},
                          {"shift_duration", o.gait_trajectory.shift_duration},
                          {"pre_swing_hold", o.gait_trajectory.pre_swing_hold},
                          {"zmp_excursion", o.gait_trajectory.zmp_excursion},
                          {"swing_clearance", o.gait_trajectory.swing_clearance},
                          {"swing_max_bulge", o.gait_trajectory.swing_max_bulge},
                          {"swing_terrain_clearance", o.gait_trajectory.swing_terrain_clearance},
                          {"swing_max_lift", o.gait_trajectory.swing_max_lift},
                          {"support_stance_clearance", o.gait_trajectory.support_stance_clearance}}},
      {"wbc", {{"knots", o.wbc.knots}, {"duration", o.wbc.duration}, {"mu", o.wbc.mu},
               {"rate_hz", o.wbc_rate_hz}, {"torque_limit_ratio", o.wbc.torque_limit_ratio},
               {"hold_last_forces", o.wbc_hold_last_forces}}},
      {"terrain_error", o.terrain_error},
      {"terrain_error_seed", o.terrain_error_seed},
      {"control", {{"kp", o.control.kp}, {"kd", o.control.kd},
                   {"rate", o.control.rate}, {"feedforward", o.control.feedforward},
                   {"posture", o.control.posture.enabled}, {"mpc", o.control.mpc},
                   {"mpc_rate", o.control.mpc_rate}}},
      {"sim", {{"mu", o.sim.contact.friction}, {"cone_friction", o.sim.contact.cone_friction},
               {"command_latency", o.sim.servo.command_latency},
               {"payload_mass", o.sim.perturbation.payload_mass},
               {"pushes", o.sim.perturbation.pushes.size()}}}};
  // Files written so far (summary.json itself is added by the caller's list).
  json files = json::array();
  for (const std::string& f : r.files) files.push_back(fs::path(f).filename().string());
  files.push_back("summary.json");
  j["files"] = files;
  return j;
}

}  // namespace

namespace {

/// What the four stages share: progress events, the current stage's timing and result, the
/// files written, and summary.json, which is written on every exit path once the folder exists
/// (RunPipeline adds the internal-error one).
class StageRunner {
 public:
  StageRunner(const PipelineOptions& options, const fs::path& dir, const ProgressCallback& progress,
              Clock::time_point t_total, PipelineResult& r)
      : options_(options), dir_(dir), progress_(progress), t_total_(t_total), r_(r) {}

  const PipelineOptions& options() const { return options_; }
  const fs::path& dir() const { return dir_; }
  PipelineResult& result() { return r_; }
  bool has_progress() const { return static_cast<bool>(progress_); }

  /// Starts stage i of r.stages.
  void Begin(std::size_t i) {
    current_ = i;
    t_stage_ = Clock::now();
    Emit(ProgressEvent::Kind::kStageStarted, r_.stages[i].name, "", nullptr);
  }

  /// Ends the current stage; returns ok.
  bool Finish(bool ok, const std::string& message) {
    StageResult& s = r_.stages[current_];
    s.status = ok ? StageStatus::kOk : StageStatus::kFailed;
    s.ms = MsSince(t_stage_);
    s.message = message;
    if (!ok) {
      r_.failed_stage = s.name;
      r_.failure = message;
    }
    Emit(ProgressEvent::Kind::kStageFinished, s.name, message, &s);
    return ok;
  }

  /// Ends the current stage as failed and writes summary.json; returns false.
  bool Fail(const std::string& message) {
    Finish(false, message);
    WriteSummary();
    return false;
  }

  void Detail(const std::string& stage, const std::string& text) {
    Emit(ProgressEvent::Kind::kDetail, stage, text, nullptr);
  }

  /// Lists a file of the run (written by someone else).
  void Add(const std::string& name) { r_.files.push_back((dir_ / name).string()); }

  /// Writes a file of the run atomically and lists it.
  void Write(const std::string& name, const std::string& bytes) {
    spot_io::WriteFileAtomically((dir_ / name).string(), bytes);
    Add(name);
  }

  /// spot_sim's summary, once the simulation ran: summary.json is built on it.
  void SetSimSummary(json j) { sim_summary_ = std::move(j); }

  void WriteSummary() {
    r_.total_ms = MsSince(t_total_);
    json j;
    if (r_.sim_ran) {
      j = sim_summary_;
    } else {
      j = {{"status", "failed"}, {"success", false},
           {"failure_reason", r_.failed_stage + ": " + r_.failure}};
    }
    j["pipeline"] = PipelineJson(r_, options_);
    Write("summary.json", j.dump(1) + "\n");
  }

 private:
  void Emit(ProgressEvent::Kind kind, const std::string& stage, const std::string& text,
            const StageResult* result) {
    if (!progress_) return;
    ProgressEvent e;
    e.kind = kind;
    e.stage = stage;
    e.text = text;
    e.result = result;
    progress_(e);
  }

  const PipelineOptions& options_;
  const fs::path& dir_;
  const ProgressCallback& progress_;
  Clock::time_point t_total_;
  PipelineResult& r_;
  Clock::time_point t_stage_;
  std::size_t current_ = 0;
  json sim_summary_;
};

/// The plan stage's output: the stones as the planner believes them and as it planned on them
/// (shrunk), and plan.json's text.
struct PlannedSteps {
  terrain_io::Terrain believed, plan_terrain;
  std::string plan_json;
};

/// The gait stage's output.
struct BuiltGait {
  spot_kinematics::Model model;
  spot_kinematics::Terrain kterrain;
  spot_kinematics::GaitResult gait;
};

/// The trajectory stage's output.
struct Reference {
  spot_control::JointTrajectory traj;
  spot_control::GaitTrajectoryStats stats;
};

// ---- plan on the shrunk stones (the simulation uses the stones themselves)
bool PlanStage(StageRunner& s, const terrain_io::Terrain& terrain, PlannedSteps* out) {
  const PipelineOptions& options = s.options();
  PipelineResult& r = s.result();
  s.Begin(0);
  try {
    out->believed = options.terrain_error > 0 ? WithTerrainError(terrain, options.terrain_error,
                                                                 options.terrain_error_seed)
                                              : terrain;
    out->plan_terrain = options.plan_shrink > 0
                            ? terrain_io::ShrinkTerrain(out->believed, options.plan_shrink)
                            : out->believed;
  } catch (const terrain_io::TerrainError& e) {
    return s.Fail("the stones shrunk by plan_shrink " + fmt("%g", options.plan_shrink) + " m: " +
                  e.what());
  }
  // A course that turns (the terrain's centreline): the left-right margin follows it unless the
  // options give a course of their own.
  auto follow = [&](footstep_planner::PlannerOptions o) {
    if (o.course.empty()) o.course = out->plan_terrain.centerline;
    return o;
  };
  footstep_planner::PlannerOptions planner = follow(options.planner);
  footstep_planner::FootstepPlan plan = footstep_planner::PlanFootsteps(out->plan_terrain, planner);
  if (!plan.is_success() && options.planner_envelope) {
    // PipelineOptions::planner_envelope: the robot's whole envelope when the preferred
    // limits find no plan.
    planner = follow(*options.planner_envelope);
    plan = footstep_planner::PlanFootsteps(out->plan_terrain, planner);
    r.plan_envelope = "robot";
  }
  r.plan_status = gcs::ToString(plan.status);
  r.plan_follows_course = !planner.course.empty();
  if (!plan.is_success()) {
    return s.Fail("no plan: " + r.plan_status + (plan.message.empty() ? "" : " (" + plan.message + ")"));
  }
  r.plan_steps = static_cast<int>(plan.steps.size()) - 1;
  r.plan_cost = plan.cost;
  r.plan_lower_bound = plan.lower_bound;
  r.plan_gap = plan.gap;
  r.plan_violations = footstep_planner::ValidatePlan(out->plan_terrain, plan, planner);
  out->plan_json = footstep_planner::PlanToJson(plan, out->plan_terrain, planner);
  s.Write("plan.json", out->plan_json);
  s.Write("plan.svg", footstep_planner::PlanToSvg(plan, out->plan_terrain));
  if (!r.plan_violations.empty()) {
    return s.Fail("the plan fails validation: " + r.plan_violations.front());
  }
  return s.Finish(true, std::to_string(r.plan_steps) + " steps, " + r.plan_status + ", cost " +
                            fmt("%g", r.plan_cost) + ", gap " + fmt("%g", r.plan_gap) +
                            (r.plan_envelope == "robot" ? " (robot envelope)" : "") +
                            (r.plan_follows_course ? ", lr margin along the course" : ""));
}

// ---- the four-foot gait from the pair plan (read back from plan.json, as a user's would be)
bool GaitStage(StageRunner& s, const PlannedSteps& plan, BuiltGait* out) {
  const PipelineOptions& options = s.options();
  PipelineResult& r = s.result();
  s.Begin(1);
  out->model = options.urdf_path.empty() ? spot_kinematics::LoadDefaultModel()
                                         : spot_kinematics::LoadModel(options.urdf_path);
  out->kterrain = spot_kinematics::FromTerrainIo(plan.plan_terrain);
  const spot_kinematics::PairPlan pair = spot_kinematics::ParsePlan(plan.plan_json, &out->kterrain);
  out->gait = spot_kinematics::BuildGait(out->model, pair, out->kterrain, options.gait);
  const spot_kinematics::GaitResult& gait = out->gait;
  r.gait_stances = static_cast<int>(gait.stances.size());
  r.gait_com_margin = gait.com_margin;
  s.Write("gait.json", spot_kinematics::GaitToJson(out->model, gait) + "\n");
  s.Write("gait.svg", spot_kinematics::GaitToSvg(out->model, gait, out->kterrain));
  if (!gait.is_success()) {
    r.gait_message = gait.message;
    return s.Fail("gait cannot be built: " + gait.message);
  }
  return s.Finish(true, std::to_string(r.gait_stances) + " stances (" +
                            std::to_string(gait.hind_steps_skipped) + " hind steps skipped, " +
                            std::to_string(gait.catch_up_steps) + " catch-up steps, CoM margin " +
                            fmt("%g", gait.com_margin) + " m)");
}

/// The WBC reference: one Ipopt problem per step, then the dense trajectory (traj.json).
bool WbcReference(StageRunner& s, const BuiltGait& g, spot_control::JointTrajectory* traj) {
  const PipelineOptions& options = s.options();
  PipelineResult& r = s.result();
  const std::vector<spot_wbc::StepSpec> specs = spot_wbc::StepsFromStances(g.gait.stances);
  r.wbc_steps = static_cast<int>(specs.size());
  const spot_wbc::GaitPlanResult wbc = spot_wbc::PlanGaitTrajectory(
      g.model, specs, options.wbc, [&](int k, int n, const spot_wbc::StepResult& step) {
        const std::string leg(spot_kinematics::LegName(specs[static_cast<std::size_t>(k)].swing));
        s.Detail("trajectory", "wbc step " + std::to_string(k + 1) + "/" + std::to_string(n) + " " +
                                   leg + ": " + (step.is_success() ? "success" : step.message()) +
                                   ", " + std::to_string(step.iterations) + " iterations, " +
                                   fmt("%.0f", step.total_ms) + " ms");
      });
  for (std::size_t k = 0; k < wbc.steps.size(); ++k) {
    if (wbc.steps[k].is_success()) {
      ++r.wbc_converged;
    } else {
      ++r.wbc_failed;
      if (r.first_failed_wbc_step < 0) r.first_failed_wbc_step = static_cast<int>(k);
    }
  }
  if (!wbc.all_success()) {
    const auto k = static_cast<std::size_t>(r.first_failed_wbc_step);
    return s.Fail("WBC failed on " + std::to_string(r.wbc_failed) + " of " +
                  std::to_string(r.wbc_steps) + " steps; first: step " + std::to_string(k + 1) +
                  " (" + std::string(spot_kinematics::LegName(specs[k].swing)) + "): " +
                  wbc.steps[k].message());
  }
  const std::vector<spot_wbc::DenseSample> dense =
      spot_wbc::DenseReference(g.model, wbc, options.wbc_rate_hz);
  s.Write("traj.json",
          spot_wbc::TrajectoryToJson(g.model, wbc, options.wbc, dense, options.wbc_rate_hz));
  *traj = JointTrajectoryFromWbc(wbc, dense, options.wbc_hold_last_forces);
  return true;
}

// ---- the joint reference the controller tracks (WBC or gait tracker)
bool TrajectoryStage(StageRunner& s, const PlannedSteps& plan, const BuiltGait& g, Reference* out) {
  const PipelineOptions& options = s.options();
  PipelineResult& r = s.result();
  s.Begin(2);
  if (options.tracker == "wbc") {
    if (!WbcReference(s, g, &out->traj)) return false;
  } else {
    // The swings clear the stones as the planner believes them (terrain error included), not
    // shrunk: the legs collide with the whole stones.
    const spot_kinematics::Terrain swing_stones = spot_kinematics::FromTerrainIo(plan.believed);
    const spot_kinematics::LegShapes shapes =
        options.urdf_path.empty() ? spot_kinematics::LoadDefaultLegShapes(g.model)
                                  : spot_kinematics::LoadLegShapes(g.model, options.urdf_path);
    out->traj = spot_control::TrajectoryFromGait(g.model, g.gait.stances, options.gait_trajectory,
                                                 &out->stats,
                                                 spot_control::SwingTerrain{&swing_stones, &shapes});
  }
  out->traj.validate();
  r.trajectory_duration = out->traj.end_time() - out->traj.start_time();
  r.trajectory_knots = static_cast<int>(out->traj.size());
  const spot_control::GaitTrajectoryStats& st = out->stats;
  std::string text = options.tracker + ": " + fmt("%.2f", r.trajectory_duration) + " s, " +
                     std::to_string(r.trajectory_knots) + " knots";
  if (options.tracker == "gait") {
    text += ", " + std::to_string(st.bulged_swings) + " swings bulged (max " +
            fmt("%.3f", st.max_swing_bulge) + " m), min support CoM margin " +
            fmt("%.3f", st.min_support_com_margin) + " m, " + std::to_string(st.raised_swings) +
            " swings raised (max lift " + fmt("%.3f", st.max_swing_lift) +
            " m), min swing clearance " + fmt("%.3f", st.min_swing_clearance) +
            " m, min stance leg clearance " + fmt("%.3f", st.min_stance_leg_clearance) +
            " m, min support stance clearance (higher stones) " +
            fmt("%.3f", st.min_support_stance_clearance) + " m";
  }
  if (options.tracker == "wbc") {
    text += ", " + std::to_string(r.wbc_converged) + "/" + std::to_string(r.wbc_steps) +
            " steps converged";
  }
  return s.Finish(true, text);
}

/// Copies a finished simulation's statistics into r.
void RecordRun(const spot_sim::RunResult& run, PipelineResult& r) {
  r.sim_ran = true;
  r.sim_status = spot_sim::ToString(run.status);
  r.arrived = run.is_success();
  r.fell = run.status == spot_sim::RunStatus::kFell;
  r.fall_time = run.fall_time;
  r.failure_time = run.failure_time;
  r.sim_failure_reason = run.failure_reason;
  r.sim_time = run.sim_time;
  r.real_time_factor = run.real_time_factor;
  r.real_time_factor_cpu = run.real_time_factor_cpu;
  r.forward_speed = run.forward_speed;
  r.torque_limit_fraction = run.torque_limit_fraction;
  r.max_friction_ratio = run.max_friction_ratio;
  r.median_slip = run.median_slip;
  r.max_slip = run.max_slip;
  r.time_two_or_fewer_feet = run.time_two_or_fewer_feet;
  r.estimator_max_position_error = run.estimator_max_position_error;
  r.estimator_final_position_error = run.estimator_final_position_error;
  r.footholds_measured = static_cast<int>(run.footholds.size());
  std::vector<double> errors;
  for (const auto& f : run.footholds) errors.push_back(f.error);
  r.median_landing_error = errors.empty() ? 0.0 : spot_io::Median(errors);
  r.max_landing_error = run.max_landing_error;
}

// ---- the simulation on the stones themselves, then the summary and the replay
void SimStage(StageRunner& s, const terrain_io::Terrain& terrain, const BuiltGait& g,
              const Reference& ref) {
  const PipelineOptions& options = s.options();
  PipelineResult& r = s.result();
  s.Begin(3);
  spot_sim::SimOptions so = options.sim;
  if (so.urdf_path.empty()) so.urdf_path = options.urdf_path;
  if (options.random_push_force != 0.0) {
    const double t0 = options.run.settle_time;
    so.perturbation.pushes.push_back(spot_sim::RandomLateralPush(
        options.random_push_force, options.random_push_duration, t0,
        t0 + ref.traj.end_time() - ref.traj.start_time(), options.random_push_seed));
  }
  spot_sim::Simulator sim(terrain.stones, so);
  spot_sim::RunOptions ro = options.run;
  ro.goal_polygon = terrain.goal;
  if (s.has_progress()) {
    ro.on_progress = [&](double t, double t_end) {
      s.Detail("sim", "t = " + fmt("%.1f", t) + " / " + fmt("%.1f", t_end) + " s");
    };
  }
  const spot_sim::RunResult run = spot_sim::RunTrajectory(sim, ref.traj, ro, options.control);
  RecordRun(run, r);
  s.Write("sim.csv", spot_sim::LogToCsv(run, sim.model()));
  spot_sim::RunSummaryInput in;
  in.gait_file = "gait.json";  // in the run folder (dir may be a staging folder)
  in.terrain_file = options.terrain_source;
  in.stances = r.gait_stances;
  in.reference = options.tracker;
  in.gait_trajectory = options.gait_trajectory;
  in.gait_trajectory_stats = ref.stats;
  in.tracker = options.control;
  s.SetSimSummary(json::parse(spot_sim::SummaryToJson(run, so, ro, in, sim.model())));
  const std::string numbers = "median landing error " + fmt("%.3f", r.median_landing_error) +
                              " m, speed " + fmt("%.3f", r.forward_speed) + " m/s, estimator drift " +
                              fmt("%.3f", r.estimator_final_position_error) + " m, real-time factor " +
                              fmt("%.1f", r.real_time_factor) + " wall / " +
                              fmt("%.1f", r.real_time_factor_cpu) + " CPU";
  if (r.arrived) {
    s.Finish(true, "arrived, " + numbers);
  } else if (r.fell) {
    s.Finish(false, "Spot fell at t = " + fmt("%.2f", run.fall_time.value_or(0.0)) + " s: " +
                        run.failure_reason + " (" + numbers + ")");
  } else {
    s.Finish(false, "Spot did not arrive" +
                        (run.failure_time ? " (t = " + fmt("%.2f", *run.failure_time) + " s)"
                                          : std::string()) +
                        ": " + run.failure_reason + " (" + numbers + ")");
  }
  // The replay (spot_view): replay.html from the files of this folder and the stones the
  // robot walked on (terrain.json), written after summary.json, which it reads.
  s.Write("terrain.json", terrain_io::TerrainToJson(terrain));
  s.Add("replay.html");
  s.WriteSummary();
  spot_view::WriteReplay(s.dir().string());
}

// The stages into r, each stopping the run (with summary.json) when it fails.
void RunStages(const terrain_io::Terrain& terrain, const PipelineOptions& options,
               const fs::path& dir, const ProgressCallback& progress, Clock::time_point t_total,
               PipelineResult& r) {
  StageRunner s(options, dir, progress, t_total, r);
  PlannedSteps plan;
  if (!PlanStage(s, terrain, &plan)) return;
  BuiltGait gait;
  if (!GaitStage(s, plan, &gait)) return;
  Reference ref;
  if (!TrajectoryStage(s, plan, gait, &ref)) return;
  SimStage(s, terrain, gait, ref);
}

}  // namespace

PipelineResult RunPipeline(const terrain_io::Terrain& terrain, const PipelineOptions& options,
                           const std::string& out_dir, const ProgressCallback& progress) {
  CheckPipelineOptions(options);
  if (out_dir.empty()) throw PipelineInputError("output directory is empty");
  const Clock::time_point t_total = Clock::now();
  PipelineResult r;
  r.tracker = options.tracker;
  for (const char* name : {"plan", "gait", "trajectory", "sim"}) {
    StageResult s;
    s.name = name;
    r.stages.push_back(s);
  }
  const fs::path dir(out_dir);
  fs::create_directories(dir);
  try {
    RunStages(terrain, options, dir, progress, t_total, r);
  } catch (const spot_io::IoError&) {
    throw;  // a file of the run cannot be written (full disk): no summary can be either
  } catch (const std::exception& e) {
    // An internal error inside a stage: the summary still says what happened.
    r.internal_error = e.what();
    for (StageResult& st : r.stages) {
      if (st.status != StageStatus::kNotRun) continue;
      st.status = StageStatus::kFailed;
      st.message = std::string("internal error: ") + e.what();
      r.failed_stage = st.name;
      r.failure = st.message;
      break;
    }
    r.total_ms = MsSince(t_total);
    json j = {{"status", "internal_error"}, {"success", false},
              {"failure_reason", r.failed_stage + ": " + r.failure}};
    const fs::path p = dir / "summary.json";
    j["pipeline"] = PipelineJson(r, options);
    spot_io::WriteFileAtomically(p.string(), j.dump(1) + "\n");
    r.files.push_back(p.string());
  }
  return r;
}

PipelineResult RunPipelineInFolder(const terrain_io::Terrain& terrain,
                                   const PipelineOptions& options, const std::string& out,
                                   const ProgressCallback& progress,
                                   const spot_io::RunFolderOptions& folder_options) {
  CheckPipelineOptions(options);
  spot_io::RunFolder folder = spot_io::RunFolder::Begin(out, folder_options);
  PipelineResult r = RunPipeline(terrain, options, folder.staging(), progress);
  // The file names as they are after the commit.
  for (std::string& f : r.files) f = (fs::path(out) / fs::path(f).filename()).string();
  folder.Commit();
  r.previous_run = folder.previous();
  return r;
}

}  // namespace spot_pipeline

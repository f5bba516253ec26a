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
  return g;
}

spot_control::GaitTrajectoryOptions DefaultPipelineGaitTrajectoryOptions() {
  spot_control::GaitTrajectoryOptions g;
  g.support_com_margin = 0.08;
  g.support_torque_ratio = 0.7;
  // Swing lifts are not raised for the terrain by default (the clearance is still measured and
  // reported): with 0.03 m the held-out field family (flat) arrived on 0 of 10 instead of 2 and
  // heights on 0 of 10 as before (docs/benchmarks_spot_sim.md, issue 12).
  g.swing_terrain_clearance = 0.0;
  return g;
}

std::string CheckCrawlOptionRanges(const PipelineOptions& o) {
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
               {"violations", r.plan_violations}, {"envelope", r.plan_envelope}};
  j["gait"] = {{"stances", r.gait_stances},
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
                {"max_crouch", o.gait.max_crouch}}},
      {"gait_reference", {{"support_com_margin", o.gait_trajectory.support_com_margin},
                          {"support_torque_ratio", o.gait_trajectory.support_torque_ratio},
                          {"swing_height", o.gait_trajectory.swing_height},
                          {"swing_duration", o.gait_trajectory.swing_duration},
                          {"shift_duration", o.gait_trajectory.shift_duration},
                          {"pre_swing_hold", o.gait_trajectory.pre_swing_hold},
                          {"zmp_excursion", o.gait_trajectory.zmp_excursion},
                          {"swing_clearance", o.gait_trajectory.swing_clearance},
                          {"swing_max_bulge", o.gait_trajectory.swing_max_bulge}}},
      {"wbc", {{"knots", o.wbc.knots}, {"duration", o.wbc.duration}, {"mu", o.wbc.mu},
               {"rate_hz", o.wbc_rate_hz}, {"torque_limit_ratio", o.wbc.torque_limit_ratio},
               {"hold_last_forces", o.wbc_hold_last_forces}}},
      {"terrain_error", o.terrain_error},
      {"terrain_error_seed", o.terrain_error_seed},
      {"control", {{"kp", o.control.kp}, {"kd", o.control.kd},
                   {"rate", o.control.rate}, {"feedforward", o.control.feedforward},
                   {"posture", o.control.posture.enabled}}},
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

// The stages into r; summary.json on every exit path (RunPipeline adds the internal-error one).
void RunStages(const terrain_io::Terrain& terrain, const PipelineOptions& options,
               const fs::path& dir, const ProgressCallback& progress, Clock::time_point t_total,
               PipelineResult& r) {

  auto emit = [&](ProgressEvent::Kind kind, const std::string& stage, const std::string& text,
                  const StageResult* result) {
    if (!progress) return;
    ProgressEvent e;
    e.kind = kind;
    e.stage = stage;
    e.text = text;
    e.result = result;
    progress(e);
  };
  auto detail = [&](const std::string& stage, const std::string& text) {
    emit(ProgressEvent::Kind::kDetail, stage, text, nullptr);
  };
  Clock::time_point t_stage;
  std::size_t current = 0;
  auto begin = [&](std::size_t i) {
    current = i;
    t_stage = Clock::now();
    emit(ProgressEvent::Kind::kStageStarted, r.stages[i].name, "", nullptr);
  };
  // Ends the current stage; returns ok so callers can `if (!finish(...)) return`.
  auto finish = [&](bool ok, const std::string& message) {
    StageResult& s = r.stages[current];
    s.status = ok ? StageStatus::kOk : StageStatus::kFailed;
    s.ms = MsSince(t_stage);
    s.message = message;
    if (!ok) {
      r.failed_stage = s.name;
      r.failure = message;
    }
    emit(ProgressEvent::Kind::kStageFinished, s.name, message, &s);
    return ok;
  };
  auto add = [&](const fs::path& p) { r.files.push_back(p.string()); };

  // summary.json is written on every exit path once the directory exists.
  nlohmann::json sim_summary;  // spot_sim's summary, if the simulation ran
  auto write_summary = [&]() {
    r.total_ms = MsSince(t_total);
    json j;
    if (r.sim_ran) {
      j = sim_summary;
    } else {
      j = {{"status", "failed"}, {"success", false},
           {"failure_reason", r.failed_stage + ": " + r.failure}};
    }
    j["pipeline"] = PipelineJson(r, options);
    const fs::path p = dir / "summary.json";
    spot_io::WriteFileAtomically(p.string(), j.dump(1) + "\n");
    add(p);
  };

  // ---- plan (and gait) on the shrunk stones; the simulation below uses `terrain` itself
  begin(0);
  terrain_io::Terrain plan_terrain, believed;
  try {
    believed = options.terrain_error > 0
                   ? WithTerrainError(terrain, options.terrain_error, options.terrain_error_seed)
                   : terrain;
    plan_terrain = options.plan_shrink > 0 ? terrain_io::ShrinkTerrain(believed, options.plan_shrink) : believed;
  } catch (const terrain_io::TerrainError& e) {
    finish(false, "the stones shrunk by plan_shrink " + fmt("%g", options.plan_shrink) + " m: " + e.what());
    write_summary();
    return;
  }
  footstep_planner::PlannerOptions planner = options.planner;
  footstep_planner::FootstepPlan plan = footstep_planner::PlanFootsteps(plan_terrain, planner);
  if (!plan.is_success() && options.planner_envelope) {
    // PipelineOptions::planner_envelope: the robot's whole envelope when the preferred
    // limits find no plan.
    planner = *options.planner_envelope;
    plan = footstep_planner::PlanFootsteps(plan_terrain, planner);
    r.plan_envelope = "robot";
  }
  r.plan_status = gcs::ToString(plan.status);
  if (!plan.is_success()) {
    finish(false, "no plan: " + r.plan_status + (plan.message.empty() ? "" : " (" + plan.message + ")"));
    write_summary();
    return;
  }
  r.plan_steps = static_cast<int>(plan.steps.size()) - 1;
  r.plan_cost = plan.cost;
  r.plan_lower_bound = plan.lower_bound;
  r.plan_gap = plan.gap;
  r.plan_violations = footstep_planner::ValidatePlan(plan_terrain, plan, planner);
  const std::string plan_json = footstep_planner::PlanToJson(plan, plan_terrain, planner);
  spot_io::WriteFileAtomically((dir / "plan.json").string(), plan_json);
  add(dir / "plan.json");
  spot_io::WriteFileAtomically((dir / "plan.svg").string(),
                                        footstep_planner::PlanToSvg(plan, plan_terrain));
  add(dir / "plan.svg");
  if (!r.plan_violations.empty()) {
    finish(false, "the plan fails validation: " + r.plan_violations.front());
    write_summary();
    return;
  }
  if (!finish(true, std::to_string(r.plan_steps) + " steps, " + r.plan_status + ", cost " +
                        fmt("%g", r.plan_cost) + ", gap " + fmt("%g", r.plan_gap) +
                        (r.plan_envelope == "robot" ? " (robot envelope)" : ""))) {
    return;
  }

  // ---- gait
  begin(1);
  const spot_kinematics::Model model = options.urdf_path.empty()
                                           ? spot_kinematics::LoadDefaultModel()
                                           : spot_kinematics::LoadModel(options.urdf_path);
  const spot_kinematics::Terrain kterrain = spot_kinematics::FromTerrainIo(plan_terrain);
  const spot_kinematics::PairPlan pair = spot_kinematics::ParsePlan(plan_json, &kterrain);
  const spot_kinematics::GaitResult gait =
      spot_kinematics::BuildGait(model, pair, kterrain, options.gait);
  r.gait_stances = static_cast<int>(gait.stances.size());
  spot_io::WriteFileAtomically((dir / "gait.json").string(),
                                spot_kinematics::GaitToJson(model, gait) + "\n");
  add(dir / "gait.json");
  spot_io::WriteFileAtomically((dir / "gait.svg").string(),
                                spot_kinematics::GaitToSvg(model, gait, kterrain));
  add(dir / "gait.svg");
  if (!gait.is_success()) {
    r.gait_message = gait.message;
    finish(false, "gait cannot be built: " + gait.message);
    write_summary();
    return;
  }
  finish(true, std::to_string(r.gait_stances) + " stances (" +
                   std::to_string(gait.hind_steps_skipped) + " hind steps skipped, " +
                   std::to_string(gait.catch_up_steps) + " catch-up steps)");

  // ---- trajectory
  begin(2);
  spot_control::JointTrajectory traj;
  spot_control::GaitTrajectoryStats gt_stats;
  if (options.tracker == "wbc") {
    const std::vector<spot_wbc::StepSpec> specs = spot_wbc::StepsFromStances(gait.stances);
    r.wbc_steps = static_cast<int>(specs.size());
    const spot_wbc::GaitPlanResult wbc = spot_wbc::PlanGaitTrajectory(
        model, specs, options.wbc, [&](int k, int n, const spot_wbc::StepResult& s) {
          const std::string leg(spot_kinematics::LegName(specs[static_cast<std::size_t>(k)].swing));
          detail("trajectory", "wbc step " + std::to_string(k + 1) + "/" + std::to_string(n) + " " +
                                   leg + ": " + (s.is_success() ? "success" : s.message()) + ", " +
                                   std::to_string(s.iterations) + " iterations, " +
                                   fmt("%.0f", s.total_ms) + " ms");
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
      finish(false, "WBC failed on " + std::to_string(r.wbc_failed) + " of " +
                        std::to_string(r.wbc_steps) + " steps; first: step " +
                        std::to_string(k + 1) + " (" +
                        std::string(spot_kinematics::LegName(specs[k].swing)) + "): " +
                        wbc.steps[k].message());
      write_summary();
      return;
    }
    const std::vector<spot_wbc::DenseSample> dense = spot_wbc::DenseReference(model, wbc, options.wbc_rate_hz);
    spot_io::WriteFileAtomically((dir / "traj.json").string(),
                                  spot_wbc::TrajectoryToJson(model, wbc, options.wbc, dense,
                                                             options.wbc_rate_hz));
    add(dir / "traj.json");
    traj = JointTrajectoryFromWbc(wbc, dense, options.wbc_hold_last_forces);
  } else {
    // The swings clear the stones as the planner believes them (terrain error included), not
    // shrunk: the legs collide with the whole stones.
    const spot_kinematics::Terrain swing_stones = spot_kinematics::FromTerrainIo(believed);
    const spot_kinematics::LegShapes shapes =
        options.urdf_path.empty() ? spot_kinematics::LoadDefaultLegShapes(model)
                                  : spot_kinematics::LoadLegShapes(model, options.urdf_path);
    traj = spot_control::TrajectoryFromGait(model, gait.stances, options.gait_trajectory, &gt_stats,
                                            spot_control::SwingTerrain{&swing_stones, &shapes});
  }
  traj.validate();
  r.trajectory_duration = traj.end_time() - traj.start_time();
  r.trajectory_knots = static_cast<int>(traj.size());
  finish(true, options.tracker + ": " + fmt("%.2f", r.trajectory_duration) + " s, " +
                   std::to_string(r.trajectory_knots) + " knots" +
                   (options.tracker == "gait"
                        ? ", " + std::to_string(gt_stats.bulged_swings) + " swings bulged (max " +
                              fmt("%.3f", gt_stats.max_swing_bulge) + " m), min support CoM margin " +
                              fmt("%.3f", gt_stats.min_support_com_margin) + " m, " +
                              std::to_string(gt_stats.raised_swings) + " swings raised (max lift " +
                              fmt("%.3f", gt_stats.max_swing_lift) + " m), min swing clearance " +
                              fmt("%.3f", gt_stats.min_swing_clearance) + " m, min stance leg clearance " +
                              fmt("%.3f", gt_stats.min_stance_leg_clearance) + " m"
                        : std::string()) +
                   (options.tracker == "wbc" ? ", " + std::to_string(r.wbc_converged) + "/" +
                                                   std::to_string(r.wbc_steps) + " steps converged"
                                             : ""));

  // ---- sim
  begin(3);
  spot_sim::SimOptions so = options.sim;
  if (so.urdf_path.empty()) so.urdf_path = options.urdf_path;
  if (options.random_push_force != 0.0) {
    const double t0 = options.run.settle_time;
    so.perturbation.pushes.push_back(spot_sim::RandomLateralPush(
        options.random_push_force, options.random_push_duration, t0,
        t0 + traj.end_time() - traj.start_time(), options.random_push_seed));
  }
  spot_sim::Simulator sim(terrain.stones, so);
  spot_sim::RunOptions ro = options.run;
  ro.goal_polygon = terrain.goal;
  if (progress) {
    ro.on_progress = [&](double t, double t_end) {
      detail("sim", "t = " + fmt("%.1f", t) + " / " + fmt("%.1f", t_end) + " s");
    };
  }
  const spot_sim::RunResult run = spot_sim::RunTrajectory(sim, traj, ro, options.control);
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
  spot_io::WriteFileAtomically((dir / "sim.csv").string(), spot_sim::LogToCsv(run, sim.model()));
  add(dir / "sim.csv");
  spot_sim::RunSummaryInput in;
  in.gait_file = "gait.json";  // in the run folder (dir may be a staging folder)
  in.terrain_file = options.terrain_source;
  in.stances = r.gait_stances;
  in.reference = options.tracker;
  in.gait_trajectory = options.gait_trajectory;
  in.gait_trajectory_stats = gt_stats;
  in.tracker = options.control;
  sim_summary = json::parse(spot_sim::SummaryToJson(run, so, ro, in, sim.model()));
  const std::string numbers = "median landing error " + fmt("%.3f", r.median_landing_error) +
                              " m, speed " + fmt("%.3f", r.forward_speed) + " m/s, estimator drift " +
                              fmt("%.3f", r.estimator_final_position_error) + " m, real-time factor " +
                              fmt("%.1f", r.real_time_factor) + " wall / " +
                              fmt("%.1f", r.real_time_factor_cpu) + " CPU";
  if (r.arrived) {
    finish(true, "arrived, " + numbers);
  } else if (r.fell) {
    finish(false, "Spot fell at t = " + fmt("%.2f", run.fall_time.value_or(0.0)) + " s: " +
                      run.failure_reason + " (" + numbers + ")");
  } else {
    finish(false, "Spot did not arrive" +
                      (run.failure_time ? " (t = " + fmt("%.2f", *run.failure_time) + " s)" : std::string()) +
                      ": " + run.failure_reason + " (" + numbers + ")");
  }
  // The replay (spot_view): replay.html from the files of this folder and the stones the
  // robot walked on (terrain.json), written after summary.json, which it reads.
  spot_io::WriteFileAtomically((dir / "terrain.json").string(), terrain_io::TerrainToJson(terrain));
  add(dir / "terrain.json");
  add(dir / "replay.html");
  write_summary();
  spot_view::WriteReplay(dir.string());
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

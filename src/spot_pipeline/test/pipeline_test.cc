// RunPipeline end to end with the gait tracker (no WBC) on the small grid, and its failure paths.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <terrain_io/terrain_file.h>

#include <terrain_io/terrain_family.h>

#include "spot_pipeline/pipeline.h"
#include "test_terrain.h"

namespace fs = std::filesystem;
using nlohmann::json;
using spot_pipeline::StageStatus;

namespace {

std::string OutDir(const std::string& name) {
  const fs::path p = fs::path(SPOT_PIPELINE_TEST_OUT) / name;
  fs::remove_all(p);
  return p.string();
}

json ReadJson(const fs::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in.good()) << p;
  std::stringstream ss;
  ss << in.rdbuf();
  return json::parse(ss.str());  // throws (test error) if it does not parse
}

TEST(Pipeline, GaitTrackerRunsEveryStageAndWritesEveryFile) {
  const std::string dir = OutDir("gait_tracker");
  spot_pipeline::PipelineOptions o;
  o.tracker = "gait";
  std::vector<std::string> started, finished;
  int details = 0;
  const auto r = spot_pipeline::RunPipeline(
      spot_pipeline_test::SmallGrid(), o, dir, [&](const spot_pipeline::ProgressEvent& e) {
        using K = spot_pipeline::ProgressEvent::Kind;
        if (e.kind == K::kStageStarted) started.push_back(e.stage);
        if (e.kind == K::kStageFinished) {
          ASSERT_NE(e.result, nullptr);
          finished.push_back(e.stage);
        }
        if (e.kind == K::kDetail) ++details;
      });
  const std::vector<std::string> stages = {"plan", "gait", "trajectory", "sim"};
  EXPECT_EQ(started, stages);
  EXPECT_EQ(finished, stages);
  EXPECT_GT(details, 0);  // sim progress
  ASSERT_EQ(r.stages.size(), 4u);
  // Every stage ran; plan, gait and trajectory succeed. Whether Spot arrives is the simulation's
  // business (spot_sim README, known issues: flat spot_gait gaits can tip over); both outcomes
  // must be reported consistently.
  for (const auto& s : r.stages) {
    EXPECT_NE(s.status, StageStatus::kNotRun) << s.name;
    EXPECT_GT(s.ms, 0.0) << s.name;
    EXPECT_FALSE(s.message.empty()) << s.name;
    if (s.name != "sim") {
      EXPECT_EQ(s.status, StageStatus::kOk) << s.name << ": " << s.message;
    }
  }
  std::cout << "[ info     ] sim: " << r.stage("sim")->message << "\n";
  EXPECT_GT(r.plan_steps, 0);
  EXPECT_EQ(r.plan_status, "optimal");
  EXPECT_TRUE(r.plan_violations.empty());
  EXPECT_GT(r.gait_stances, r.plan_steps);  // front and hind swings
  EXPECT_EQ(r.tracker, "gait");
  EXPECT_EQ(r.wbc_steps, 0);
  EXPECT_GT(r.trajectory_duration, 1.0);
  EXPECT_TRUE(r.sim_ran);
  EXPECT_GT(r.sim_time, 0.0);
  EXPECT_GT(r.real_time_factor, 0.0);
  EXPECT_LE(r.median_landing_error, r.max_landing_error);
  if (r.arrived) {
    EXPECT_EQ(r.stage("sim")->status, StageStatus::kOk);
    EXPECT_TRUE(r.failed_stage.empty());
    EXPECT_EQ(r.sim_status, "arrived");
    EXPECT_GT(r.footholds_measured, 0);
    EXPECT_LT(r.median_landing_error, 0.05);
  } else {
    EXPECT_EQ(r.stage("sim")->status, StageStatus::kFailed);
    EXPECT_EQ(r.failed_stage, "sim");
    EXPECT_NE(r.sim_status, "arrived");
    EXPECT_EQ(r.fell, r.sim_status == "fell");
    EXPECT_EQ(r.fell, r.fall_time.has_value());
    const std::string want = r.fell ? "Spot fell at t = " : "Spot did not arrive";
    EXPECT_EQ(r.failure.rfind(want, 0), 0u) << r.failure;
  }

  for (const char* f : {"plan.json", "gait.json", "summary.json"}) {
    SCOPED_TRACE(f);
    EXPECT_NO_THROW((void)ReadJson(fs::path(dir) / f));
  }
  for (const char* f : {"plan.svg", "gait.svg", "sim.csv"}) {
    EXPECT_GT(fs::file_size(fs::path(dir) / f), 100u) << f;
  }
  EXPECT_FALSE(fs::exists(fs::path(dir) / "traj.json"));  // gait tracker: no WBC file
  std::ifstream csv(fs::path(dir) / "sim.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t,x,y,z,qw,qx,qy,qz", 0), 0u) << header;
  // plan.json, plan.svg, gait.json, gait.svg, sim.csv, terrain.json, replay.html, summary.json
  EXPECT_EQ(r.files.size(), 8u);
  // The replay (spot_view) of the run, and the stones it shows: the terrain simulated.
  EXPECT_GT(fs::file_size(fs::path(dir) / "replay.html"), 100000u);
  EXPECT_EQ(terrain_io::LoadTerrainFile((fs::path(dir) / "terrain.json").string()).stones.size(),
            spot_pipeline_test::SmallGrid().stones.size());

  const json plan = ReadJson(fs::path(dir) / "plan.json");
  EXPECT_EQ(plan["steps"].size(), static_cast<std::size_t>(r.plan_steps + 1));
  const json gait = ReadJson(fs::path(dir) / "gait.json");
  EXPECT_EQ(gait["stances"].size(), static_cast<std::size_t>(r.gait_stances));

  const json s = ReadJson(fs::path(dir) / "summary.json");
  for (const char* k : {"status", "success", "fall_time", "failure_time", "failure_reason",
                        "final_stance_reached", "goal_reached", "final_feet", "footholds",
                        "real_time_factor", "pipeline"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(s["status"], r.sim_status);
  EXPECT_EQ(s["success"], r.arrived);
  const json& p = s["pipeline"];
  for (const char* k : {"tracker", "arrived", "failed_stage", "failure", "total_ms", "stages",
                        "plan", "gait", "trajectory", "sim", "options", "files"}) {
    EXPECT_TRUE(p.contains(k)) << k;
  }
  EXPECT_EQ(p["tracker"], "gait");
  EXPECT_EQ(p["arrived"], r.arrived);
  ASSERT_EQ(p["stages"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(p["stages"][i]["name"], r.stages[i].name);
    EXPECT_EQ(p["stages"][i]["status"], spot_pipeline::ToString(r.stages[i].status));
    EXPECT_TRUE(p["stages"][i].contains("ms"));
  }
  EXPECT_EQ(p["files"].size(), 8u);
  EXPECT_EQ(p["plan"]["steps"], r.plan_steps);
  EXPECT_EQ(p["gait"]["stances"], r.gait_stances);
  EXPECT_EQ(p["sim"]["arrived"], r.arrived);
  EXPECT_EQ(p["sim"]["status"], r.sim_status);
  for (const char* k : {"median_landing_error", "max_landing_error", "real_time_factor",
                        "sim_time", "fell", "fall_time"}) {
    EXPECT_TRUE(p["sim"].contains(k)) << k;
  }
  EXPECT_EQ(p["options"]["planner"]["lr_margin"], 0.3);
}

// The plan is made on the stones shrunk by plan_shrink (the simulation on the stones
// themselves): every foothold of plan.json keeps that margin to its stone's edges, which the
// unshrunk optimum does not (GCS optima lie on edges). Too large a margin fails the plan stage
// and names the option.
TEST(Pipeline, PlanShrinkKeepsFootholdsOffTheStoneEdges) {
  const terrain_io::Terrain grid = spot_pipeline_test::SmallGrid();
  const terrain_io::Terrain inner = terrain_io::ShrinkTerrain(grid, 0.05 - 1e-6);
  const std::string dir = OutDir("plan_shrink");
  spot_pipeline::PipelineOptions o;
  o.tracker = "gait";
  o.plan_shrink = 0.05;
  const auto r = spot_pipeline::RunPipeline(grid, o, dir);
  ASSERT_EQ(r.stage("plan")->status, StageStatus::kOk) << r.failure;
  const json plan = ReadJson(fs::path(dir) / "plan.json");
  ASSERT_GE(plan["steps"].size(), 2u);
  for (const auto& st : plan["steps"]) {
    for (const char* side : {"left", "right"}) {
      const Eigen::Vector2d p(st[side][0].get<double>(), st[side][1].get<double>());
      EXPECT_GE(inner.FindStone(p), 0) << side << " foot at " << p.transpose() << " is within 5 cm of an edge";
    }
  }
  const json s = ReadJson(fs::path(dir) / "summary.json");
  EXPECT_DOUBLE_EQ(s["pipeline"]["options"]["plan_shrink"].get<double>(), 0.05);

  o.plan_shrink = 0.5;  // nothing left of 0.3 m stones (0.5 m: the documented maximum)
  const auto big = spot_pipeline::RunPipeline(grid, o, OutDir("plan_shrink_big"));
  EXPECT_EQ(big.failed_stage, "plan");
  EXPECT_NE(big.failure.find("plan_shrink"), std::string::npos) << big.failure;
  o.plan_shrink = -0.1;
  EXPECT_THROW(spot_pipeline::CheckPipelineOptions(o), spot_pipeline::PipelineInputError);
  o.plan_shrink = 0.6;
  EXPECT_THROW(spot_pipeline::CheckPipelineOptions(o), spot_pipeline::PipelineInputError);
}

TEST(Pipeline, NoPlanStopsAtThePlanStage) {
  const std::string dir = OutDir("no_plan");
  terrain_io::GridTerrainOptions g;
  g.rows = 2;
  g.cols = 3;
  g.stone_size = 0.3;
  g.gap = 0.6;  // wider than a 0.4 m step
  spot_pipeline::PipelineOptions o;
  o.tracker = "gait";
  const auto r = spot_pipeline::RunPipeline(terrain_io::GenerateGridTerrain(g), o, dir);
  EXPECT_FALSE(r.arrived);
  EXPECT_EQ(r.failed_stage, "plan");
  EXPECT_EQ(r.stage("plan")->status, StageStatus::kFailed);
  EXPECT_EQ(r.stage("gait")->status, StageStatus::kNotRun);
  EXPECT_EQ(r.stage("sim")->status, StageStatus::kNotRun);
  EXPECT_FALSE(fs::exists(fs::path(dir) / "plan.json"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "sim.csv"));
  const json s = ReadJson(fs::path(dir) / "summary.json");
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["success"], false);
  EXPECT_EQ(s["pipeline"]["failed_stage"], "plan");
}

// An exception inside a stage (here thrown by the progress callback as the gait stage starts)
// is an internal error: the summary still says what happened and where (issue 15: "on an
// internal error no summary.json is written although the code says it always is").
TEST(Pipeline, InternalErrorStillWritesTheSummary) {
  const std::string dir = OutDir("internal_error");
  spot_pipeline::PipelineOptions o;
  o.tracker = "gait";
  const auto r = spot_pipeline::RunPipeline(
      spot_pipeline_test::SmallGrid(), o, dir, [](const spot_pipeline::ProgressEvent& e) {
        if (e.kind == spot_pipeline::ProgressEvent::Kind::kStageStarted && e.stage == "gait") {
          throw std::runtime_error("injected failure");
        }
      });
  EXPECT_EQ(r.internal_error, "injected failure");
  EXPECT_EQ(r.failed_stage, "gait");
  EXPECT_EQ(r.stage("plan")->status, StageStatus::kOk);
  EXPECT_EQ(r.stage("gait")->status, StageStatus::kFailed);
  EXPECT_EQ(r.stage("sim")->status, StageStatus::kNotRun);
  const json s = ReadJson(fs::path(dir) / "summary.json");
  EXPECT_EQ(s["status"], "internal_error");
  EXPECT_EQ(s["success"], false);
  EXPECT_NE(s["failure_reason"].get<std::string>().find("injected failure"), std::string::npos);
  EXPECT_EQ(s["pipeline"]["failed_stage"], "gait");
  // The files list names what is there: the plan, and the summary once.
  const json files = s["pipeline"]["files"];
  EXPECT_EQ(std::count(files.begin(), files.end(), json("summary.json")), 1);
  EXPECT_TRUE(fs::exists(fs::path(dir) / "plan.json"));
}

// RunPipelineInFolder: the folder is replaced as a unit; the previous run is kept whole as
// .prev, and no file of one run sits beside another's (issue 15: "after kill -9 of a rerun, the
// new plan and gait sit beside the old trajectory, log and an 'arrived' summary.json").
TEST(Pipeline, RunInFolderReplacesTheRunAsAUnit) {
  const std::string out = OutDir("unit_run");
  fs::remove_all(out + ".prev");
  spot_pipeline::PipelineOptions o;
  o.tracker = "gait";
  // A first run that fails at the plan (no plan.json), then one that plans.
  terrain_io::GridTerrainOptions g;
  g.rows = 2;
  g.cols = 3;
  g.stone_size = 0.3;
  g.gap = 0.6;
  const auto first = spot_pipeline::RunPipelineInFolder(terrain_io::GenerateGridTerrain(g), o, out);
  EXPECT_EQ(first.failed_stage, "plan");
  EXPECT_TRUE(first.previous_run.empty());
  ASSERT_TRUE(fs::exists(fs::path(out) / "summary.json"));
  EXPECT_FALSE(fs::exists(fs::path(out) / "plan.json"));
  // The second run stops after the gait (injected), so it is quick.
  const auto second = spot_pipeline::RunPipelineInFolder(
      spot_pipeline_test::SmallGrid(), o, out, [](const spot_pipeline::ProgressEvent& e) {
        if (e.kind == spot_pipeline::ProgressEvent::Kind::kStageStarted && e.stage == "trajectory") {
          throw std::runtime_error("stop here");
        }
      });
  EXPECT_EQ(second.previous_run, out + ".prev");
  EXPECT_TRUE(fs::exists(fs::path(out) / "plan.json"));
  EXPECT_TRUE(fs::exists(fs::path(out) / "gait.json"));
  EXPECT_EQ(ReadJson(fs::path(out) / "summary.json")["status"], "internal_error");
  EXPECT_EQ(ReadJson(fs::path(out + ".prev") / "summary.json")["pipeline"]["failed_stage"], "plan");
  EXPECT_FALSE(fs::exists(fs::path(out + ".prev") / "plan.json"));
  for (const std::string& f : second.files) {
    EXPECT_EQ(fs::path(f).parent_path(), fs::path(out)) << f;
    EXPECT_TRUE(fs::exists(f)) << f;
  }
  // No staging folder is left beside it.
  for (const auto& e : fs::directory_iterator(fs::path(out).parent_path())) {
    EXPECT_EQ(e.path().filename().string().find(".unit_run.staging-"), std::string::npos) << e.path();
  }
  // A folder that is not a run is refused and left alone.
  const std::string other = OutDir("not_a_run");
  fs::create_directories(other);
  std::ofstream(fs::path(other) / "notes.txt") << "keep me";
  EXPECT_THROW((void)spot_pipeline::RunPipelineInFolder(spot_pipeline_test::SmallGrid(), o, other),
               spot_io::IoError);
  EXPECT_TRUE(fs::exists(fs::path(other) / "notes.txt"));
  EXPECT_FALSE(fs::exists(fs::path(other) / "summary.json"));
}

// PipelineOptions::planner_envelope: a family terrain on which the preferred limits find no
// plan (field seed 1: 0.42 m pitch, rotated stones) plans with the robot's envelope; without
// the fallback it stops at the plan stage. (The gait stage is made to fail at once, with a CoM
// margin no triangle has, to keep the test short.)
TEST(Pipeline, RobotEnvelopePlansWhereThePreferredLimitsDoNot) {
  terrain_io::TerrainFamilyOptions fo;
  fo.family = terrain_io::TerrainFamily::kField;
  fo.seed = 1;
  const terrain_io::Terrain terrain = terrain_io::GenerateFamilyTerrain(fo);
  spot_pipeline::PipelineOptions o;
  o.tracker = "gait";
  o.gait.com_margin = 1.0;
  const std::string dir = OutDir("envelope");
  const auto r = spot_pipeline::RunPipeline(terrain, o, dir);
  EXPECT_EQ(r.stage("plan")->status, StageStatus::kOk) << r.failure;
  EXPECT_EQ(r.plan_envelope, "robot");
  EXPECT_EQ(r.failed_stage, "gait");
  const json s = ReadJson(fs::path(dir) / "summary.json");
  EXPECT_EQ(s["pipeline"]["plan"]["envelope"], "robot");
  const json plan = ReadJson(fs::path(dir) / "plan.json");
  EXPECT_DOUBLE_EQ(plan["options"]["sprawl_x"].get<double>(), 0.5);
  o.planner_envelope.reset();
  const auto none = spot_pipeline::RunPipeline(terrain, o, OutDir("envelope_none"));
  EXPECT_EQ(none.failed_stage, "plan");
  EXPECT_EQ(none.plan_envelope, "preferred");
}

TEST(Pipeline, GaitFailureIsReported) {
  // Without the left-right margin the planner lets the front feet meet: no crawl walks that
  // (spot_kinematics README); the default terrain's plan fails at the gait stage.
  const std::string dir = OutDir("no_lr_margin");
  spot_pipeline::PipelineOptions o;
  o.tracker = "gait";
  o.planner = footstep_planner::PlannerOptions{};
  const auto r = spot_pipeline::RunPipeline(terrain_io::DefaultTerrain(), o, dir);
  EXPECT_FALSE(r.arrived);
  EXPECT_EQ(r.failed_stage, "gait") << r.failure;
  EXPECT_NE(r.failure.find("gait cannot be built"), std::string::npos) << r.failure;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "plan.json"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "gait.json"));  // the partial gait with its error
  EXPECT_FALSE(fs::exists(fs::path(dir) / "sim.csv"));
  const json s = ReadJson(fs::path(dir) / "summary.json");
  EXPECT_EQ(s["pipeline"]["failed_stage"], "gait");
}

// Terrain error: every stone keeps its shape and height and moves by <= the error, the offsets
// differ per stone and repeat with the seed; the planning mu's pyramid lies inside the
// simulator's cone.
TEST(Pipeline, TerrainErrorMovesEveryStoneByAtMostTheError) {
  const terrain_io::Terrain t = spot_pipeline_test::SmallGrid();
  const terrain_io::Terrain a = spot_pipeline::WithTerrainError(t, 0.02, 7);
  const terrain_io::Terrain b = spot_pipeline::WithTerrainError(t, 0.02, 7);
  const terrain_io::Terrain c = spot_pipeline::WithTerrainError(t, 0.02, 8);
  ASSERT_EQ(a.stones.size(), t.stones.size());
  double largest = 0.0, diff_seed = 0.0;
  std::vector<Eigen::Vector2d> offsets;
  for (std::size_t i = 0; i < t.stones.size(); ++i) {
    const Eigen::Vector2d d = a.stones[i].vertices()[0] - t.stones[i].vertices()[0];
    for (std::size_t k = 0; k < t.stones[i].vertices().size(); ++k) {
      EXPECT_LT((a.stones[i].vertices()[k] - t.stones[i].vertices()[k] - d).norm(), 1e-12);
      EXPECT_EQ(a.stones[i].vertices()[k], b.stones[i].vertices()[k]);
    }
    EXPECT_EQ(a.stones[i].z(), t.stones[i].z());
    EXPECT_LE(d.norm(), 0.02 + 1e-12);
    largest = std::max(largest, d.norm());
    diff_seed = std::max(diff_seed, (c.stones[i].vertices()[0] - a.stones[i].vertices()[0]).norm());
    offsets.push_back(d);
  }
  EXPECT_GT(largest, 0.01);
  EXPECT_GT(diff_seed, 0.0);
  EXPECT_GT((offsets.front() - offsets.back()).norm(), 1e-3);
  const spot_pipeline::PipelineOptions o;
  EXPECT_LE(o.wbc.mu * std::sqrt(2.0), o.sim.contact.friction);
}

TEST(Pipeline, BadOptionsThrowAndWriteNothing) {
  const std::string dir = OutDir("bad_options");
  spot_pipeline::PipelineOptions o;
  o.tracker = "wcb";
  EXPECT_THROW((void)spot_pipeline::RunPipeline(spot_pipeline_test::SmallGrid(), o, dir),
               spot_pipeline::PipelineInputError);
  o.tracker = "wbc";
  o.wbc.knots = 2;
  EXPECT_THROW(spot_pipeline::CheckPipelineOptions(o), spot_pipeline::PipelineInputError);
  o = spot_pipeline::PipelineOptions();
  o.planner.step = -1;
  EXPECT_THROW(spot_pipeline::CheckPipelineOptions(o), spot_pipeline::PipelineInputError);
  o = spot_pipeline::PipelineOptions();
  o.control.rate = 0;
  EXPECT_THROW(spot_pipeline::CheckPipelineOptions(o), spot_pipeline::PipelineInputError);
  o = spot_pipeline::PipelineOptions();
  o.terrain_error = -0.01;
  EXPECT_THROW(spot_pipeline::CheckPipelineOptions(o), spot_pipeline::PipelineInputError);
  o = spot_pipeline::PipelineOptions();
  o.random_push_force = 100.0;
  o.random_push_duration = 0.0;
  EXPECT_THROW(spot_pipeline::CheckPipelineOptions(o), spot_pipeline::PipelineInputError);
  EXPECT_FALSE(fs::exists(dir));
  const spot_pipeline::PipelineOptions defaults;
  EXPECT_NO_THROW(spot_pipeline::CheckPipelineOptions(defaults));
}

}  // namespace

namespace {

// The WBC tracker on the shortest gait (2 x 2 grid: 2 footsteps, 4 stances, 3 WBC steps).
// Either every step converges (then traj.json is written and the simulation runs) or the
// failure is reported at the trajectory stage with nothing of the trajectory written
// (2026-12-12: spot_kinematics' turned stances violate spot_wbc's 0.1 rad orientation bound on
// grids, "end_state:orientation", so this checks the failure path today).
TEST(Pipeline, WbcTrackerOnAShortGait) {
  const std::string dir = OutDir("wbc_short");
  terrain_io::GridTerrainOptions g;
  g.rows = 2;
  g.cols = 2;
  g.stone_size = 0.3;
  g.gap = 0.06;
  spot_pipeline::PipelineOptions o;
  EXPECT_EQ(o.tracker, "gait");  // the default: the better measured arrival (issue 11)
  o.tracker = "wbc";
  std::vector<std::string> details;
  const auto r = spot_pipeline::RunPipeline(
      terrain_io::GenerateGridTerrain(g), o, dir, [&](const spot_pipeline::ProgressEvent& e) {
        if (e.kind == spot_pipeline::ProgressEvent::Kind::kDetail && e.stage == "trajectory") {
          details.push_back(e.text);
        }
      });
  ASSERT_EQ(r.stage("plan")->status, StageStatus::kOk) << r.failure;
  ASSERT_EQ(r.stage("gait")->status, StageStatus::kOk) << r.failure;
  EXPECT_NE(r.stage("trajectory")->status, StageStatus::kNotRun);
  EXPECT_GT(r.wbc_steps, 0);
  EXPECT_LE(r.wbc_steps, 4);
  EXPECT_EQ(r.wbc_converged + r.wbc_failed, r.wbc_steps);
  EXPECT_EQ(details.size(), static_cast<std::size_t>(r.wbc_steps));  // one line per WBC step
  const json s = ReadJson(fs::path(dir) / "summary.json");
  EXPECT_EQ(s["pipeline"]["trajectory"]["wbc_steps"], r.wbc_steps);
  EXPECT_EQ(s["pipeline"]["trajectory"]["wbc_converged"], r.wbc_converged);
  std::cout << "[ info     ] trajectory: " << r.stage("trajectory")->message << "\n";
  if (r.wbc_failed > 0) {
    EXPECT_EQ(r.failed_stage, "trajectory");
    EXPECT_EQ(r.failure.rfind("WBC failed on ", 0), 0u) << r.failure;
    EXPECT_GE(r.first_failed_wbc_step, 0);
    EXPECT_FALSE(fs::exists(fs::path(dir) / "traj.json"));
    EXPECT_FALSE(fs::exists(fs::path(dir) / "sim.csv"));
    EXPECT_FALSE(r.sim_ran);
    EXPECT_EQ(s["pipeline"]["failed_stage"], "trajectory");
  } else {
    EXPECT_EQ(r.stage("trajectory")->status, StageStatus::kOk);
    const json traj = ReadJson(fs::path(dir) / "traj.json");
    EXPECT_EQ(traj["format"], "spot_wbc_trajectory");
    EXPECT_EQ(traj["status"], "ok");
    EXPECT_TRUE(r.sim_ran);
    EXPECT_TRUE(fs::exists(fs::path(dir) / "sim.csv"));
  }
}

}  // namespace

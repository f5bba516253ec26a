// sim.csv / summary.json, and the spot_sim CLI (exit codes, atomic outputs).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <spot_kinematics/gait.h>
#include <terrain_io/terrain_file.h>

#include "spot_sim/sim_io.h"
#include "test_util.h"

namespace spot_sim {
namespace {

namespace fs = std::filesystem;

using test::model;

spot_kinematics::GaitResult FlatGaitResult(int n, double step) {
  return spot_kinematics::BuildGait(model(), spot_kinematics::StraightPairPlan(n, step), test::FlatKinematicsTerrain());
}

// gait.json reading: spot_kinematics' gait_file_test (the one gait reader).

TEST(SimOutputs, CsvAndSummary) {
  RunResult r;
  r.status = RunStatus::kFell;
  r.fall_time = 1.25;
  r.failure_time = 1.25;
  r.failure_reason = "roll";
  LogRow row;
  row.base = Eigen::Isometry3d::Identity();
  row.q.setZero();
  for (auto& f : row.feet) f.setZero();
  row.q(2) = -1.5;
  row.contact = {true, false, true, true};
  r.log = {row, row};
  r.log[1].t = 0.01;
  // The reference (the replay's ghost) and the CoM: row 0 without a reference base pose.
  r.log[1].base_ref = Eigen::Isometry3d(Eigen::Translation3d(1.5, -0.25, 0.5));
  r.log[1].q_ref(11) = -1.25;
  r.log[1].com = Eigen::Vector3d(0.125, 0.25, 0.375);
  const std::string csv = LogToCsv(r, model());
  std::istringstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,x,y,z,qw,qx,qy,qz,roll,pitch,yaw,front_left_hip_x,", 0), 0u) << header;
  EXPECT_NE(header.find(",contact_rear_right"), std::string::npos);
  for (const char* col : {",est_x,", ",cmd_front_left_hip_x,", ",tau_rear_right_knee,",
                          ",foot_front_left_x,", ",force_rear_right_z,", ",switch_rear_right"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  EXPECT_NE(header.find(",switch_rear_right,ref_x,ref_y,ref_z,ref_qw,ref_qx,ref_qy,ref_qz,ref_front_left_hip_x,"),
            std::string::npos);
  const std::string suffix = ",ref_rear_right_knee,com_x,com_y,com_z";
  ASSERT_GT(header.size(), suffix.size());
  EXPECT_EQ(header.substr(header.size() - suffix.size()), suffix) << header;
  int rows = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), std::count(header.begin(), header.end(), ','));
    lines.push_back(line);
  }
  EXPECT_EQ(rows, 2);
  ASSERT_EQ(lines.size(), 2u);
  // The last 22 cells: ref base (7), ref joints (12), CoM (3).
  auto tail = [](const std::string& l) {
    std::vector<std::string> cells;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    return std::vector<std::string>(cells.end() - 22, cells.end());
  };
  const auto t0 = tail(lines[0]), t1 = tail(lines[1]);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(t0[static_cast<std::size_t>(i)], "nan") << i;
  EXPECT_EQ(t1[0], "1.5");
  EXPECT_EQ(t1[1], "-0.25");
  EXPECT_EQ(t1[2], "0.5");
  EXPECT_EQ(t1[3], "1");  // qw of the identity rotation
  EXPECT_EQ(t1[7 + 11], "-1.25");
  EXPECT_EQ(t1[19], "0.125");
  EXPECT_EQ(t1[20], "0.25");
  EXPECT_EQ(t1[21], "0.375");
  const auto j = nlohmann::json::parse(SummaryToJson(r, SimOptions{}, RunOptions{}, RunSummaryInput{}, model()));
  EXPECT_EQ(j["status"], "fell");
  EXPECT_EQ(j["success"], false);
  EXPECT_EQ(j["fall_time"], 1.25);
  EXPECT_EQ(j["options"]["controller"]["kp"], 2000.0);
  EXPECT_EQ(j["options"]["controller"]["kd"], 100.0);
  EXPECT_EQ(j["options"]["contact"]["friction"], 0.8);
  EXPECT_EQ(j["options"]["world"]["time_step"], 0.002);
  for (const char* key : {"forward_speed", "torque_limit_fraction", "max_friction_ratio", "slip",
                          "time_two_or_fewer_feet", "estimator_error", "real_time_factor_wall",
                          "real_time_factor_cpu", "cpu_time"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

// ---- CLI ----

struct Cli {
  fs::path dir;
  explicit Cli(const std::string& name) : dir(fs::path(SPOT_SIM_TEST_DIR) / name) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  int run(const std::string& args) const {
    const std::string cmd = std::string(SPOT_SIM_EXE) + " " + args + " --quiet > " +
                            (dir / "stdout.txt").string() + " 2> " + (dir / "stderr.txt").string();
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  void write(const std::string& file, const std::string& text) const {
    std::ofstream(dir / file) << text;
  }
  nlohmann::json summary() const {
    std::ifstream in(dir / "out" / "summary.json");
    return nlohmann::json::parse(in);
  }
};

terrain_io::Terrain TerrainWith(std::vector<terrain_io::Stone> stones, double goal_x0) {
  terrain_io::Terrain t;
  t.stones = std::move(stones);
  t.start.left = Eigen::Vector2d(0.3, 0.17);
  t.start.right = Eigen::Vector2d(0.3, -0.17);
  t.goal = {{goal_x0, -0.6}, {2.0, -0.6}, {2.0, 0.6}, {goal_x0, 0.6}};
  return t;
}

TEST(Cli, WalksAGaitFileAndWritesBothOutputs) {
  const Cli c("ok");
  // One front step (plus the hind step that may follow): multi-step spot_gait gaits can tip over
  // at the first front-right swing (README, known issues).
  c.write("gait.json", spot_kinematics::GaitToJson(model(), FlatGaitResult(1, 0.15)));
  terrain_io::SaveTerrainFile(TerrainWith({test::square("ground", -1.5, 2.0, -1.0, 1.0)}, 0.25),
                              (c.dir / "t.json").string());
  const std::string d = c.dir.string();
  ASSERT_EQ(c.run("--gait " + d + "/gait.json --terrain " + d + "/t.json --out " + d + "/out"), 0);
  const auto j = c.summary();
  EXPECT_EQ(j["status"], "arrived");
  EXPECT_GE(j["footholds"].size(), 1u);
  EXPECT_LE(j["max_landing_error"].get<double>(), 0.02);
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  std::ifstream csv(c.dir / "out" / "sim.csv");
  const int lines = static_cast<int>(std::count(std::istreambuf_iterator<char>(csv), {}, '\n'));
  // 100 Hz over the trajectory (plus the header).
  EXPECT_NEAR(lines, 100.0 * j["sim_time"].get<double>() - 100 * 0.5, 3.0);
  for (const auto& e : fs::directory_iterator(c.dir / "out")) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
}

// A gait with a foothold off every stone is bad input (exit 2, issue 15: the gait is checked
// against its terrain); a fall of a valid gait (here a 2.5 kN lateral push) is a result: exit 3
// with the fall time.
TEST(Cli, FootOffAStoneIsBadInputAndAFallExitsThree) {
  const Cli c("fall");
  c.write("gait.json", spot_kinematics::GaitToJson(model(), FlatGaitResult(1, 0.20)));
  terrain_io::SaveTerrainFile(
      TerrainWith({test::square("start", -1.5, 0.42, -1.0, 1.0), test::square("far", 0.75, 2.0, -1.0, 1.0)}, 0.8),
      (c.dir / "t.json").string());
  const std::string d = c.dir.string();
  ASSERT_EQ(c.run("--gait " + d + "/gait.json --terrain " + d + "/t.json --out " + d + "/out"), 2);
  EXPECT_FALSE(fs::exists(c.dir / "out" / "summary.json"));
  terrain_io::SaveTerrainFile(TerrainWith({test::square("ground", -1.5, 2.0, -1.0, 1.0)}, 0.8),
                              (c.dir / "ground.json").string());
  ASSERT_EQ(c.run("--gait " + d + "/gait.json --terrain " + d + "/ground.json --out " + d +
                  "/out --push 0.6,0.4,0,2500,0"),
            3);
  const auto j = c.summary();
  EXPECT_EQ(j["status"], "fell");
  EXPECT_TRUE(j["fall_time"].is_number());
}

TEST(Cli, BadInputExitsTwoAndWritesNothing) {
  const Cli c("bad");
  const std::string d = c.dir.string();
  c.write("gait.json", "{\"stances\": []}");
  terrain_io::SaveTerrainFile(TerrainWith({test::square("ground", -1.5, 2.0, -1.0, 1.0)}, 0.35),
                              (c.dir / "t.json").string());
  EXPECT_EQ(c.run("--gait " + d + "/gait.json --terrain " + d + "/t.json --out " + d + "/out"), 2);
  EXPECT_EQ(c.run("--gait " + d + "/missing.json --terrain " + d + "/t.json --out " + d + "/out"), 2);
  EXPECT_EQ(c.run("--gait " + d + "/gait.json --terrain " + d + "/nope.json --out " + d + "/out"), 2);
  EXPECT_EQ(c.run("--gait " + d + "/gait.json --terrain " + d + "/t.json --out " + d + "/out --rate 0"), 2);
  EXPECT_EQ(c.run("--gait " + d + "/gait.json --terrain " + d + "/t.json --out " + d + "/out --mode fast"), 2);
  EXPECT_EQ(c.run("--terrain " + d + "/t.json --out " + d + "/out"), 2);
  EXPECT_FALSE(fs::exists(c.dir / "out" / "summary.json"));
}

}  // namespace
}  // namespace spot_sim

namespace spot_sim {
namespace {

// The robot's options on the CLI: bad values exit 2 before anything is written; good ones reach
// the simulator (the summary lists them as used).
TEST(Cli, RobotOptionsAreCheckedAndApplied) {
  const Cli c("robot_options");
  c.write("gait.json", spot_kinematics::GaitToJson(model(), FlatGaitResult(1, 0.15)));
  terrain_io::SaveTerrainFile(TerrainWith({test::square("ground", -1.5, 2.0, -1.0, 1.0)}, 0.25),
                              (c.dir / "t.json").string());
  const std::string d = c.dir.string();
  const std::string base = "--gait " + d + "/gait.json --terrain " + d + "/t.json --out " + d + "/out ";
  for (const char* bad : {"--payload-offset 1,2", "--push 1,2,3", "--push 1,-1,0,0,0", "--sim-mu -1",
                          "--command-latency -0.1", "--encoder-noise -1", "--servo-mode fast",
                          "--payload-mass -2", "--random-push 100 --random-push-duration 0"}) {
    EXPECT_EQ(c.run(base + bad), 2) << bad;
    EXPECT_FALSE(fs::exists(c.dir / "out" / "summary.json")) << bad;
  }
  const int rc = c.run(base + "--payload-mass 5 --payload-offset 0,0,0.1 --push 1,0.2,0,50,0 "
                              "--random-push 30 --command-latency 0.004 --sim-mu 0.7 --gyro-bias 1e-4");
  ASSERT_TRUE(rc == 0 || rc == 3) << rc;
  const auto j = c.summary();
  const auto& o = j["options"];
  EXPECT_EQ(o["perturbation"]["payload_mass"], 5.0);
  EXPECT_EQ(o["perturbation"]["payload_offset"][2], 0.1);
  ASSERT_EQ(o["perturbation"]["pushes"].size(), 2u);  // the given one and the random one
  EXPECT_EQ(o["perturbation"]["pushes"][0]["force"][1], 50.0);
  EXPECT_EQ(std::abs(o["perturbation"]["pushes"][1]["force"][1].get<double>()), 30.0);
  EXPECT_EQ(o["servo"]["command_latency"], 0.004);
  EXPECT_EQ(o["contact"]["friction"], 0.7);
  EXPECT_EQ(o["contact"]["cone_friction"], true);
  EXPECT_EQ(o["sensors"]["gyro_bias"], 1e-4);
}

}  // namespace
}  // namespace spot_sim

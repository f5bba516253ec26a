// spot_launch pipeline as a user runs it (a ctest fixture: spot_bridge_mcap_readback reads its
// run.mcap afterwards).
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "test_util.h"

using namespace spot_bridge_test;

TEST(Launch, PipelineLockstepArrivesLikeTheInProcessRunAndSurvivesKillingThePlanner) {
  // spot_launch pipeline --lockstep on the default terrain, with the planner SIGKILLed 1.5 s in
  // (restartable in the description: it comes back, plans the same terrain, the reference is
  // kept). Spot arrives, in >= 5 processes, every landing within 1 cm of the in-process
  // spot_pipeline run's (same tracker "gait", same options; the DDS robot's servo at 1 kHz with
  // 500 Hz commands, the in-process one at spot_sim's 2 ms step).
  const std::string dir = std::string(SPOT_BRIDGE_TEST_OUT) + "/launch";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const int domain = RandomDomain();
  Child launch, inproc;
  Start(launch, Node("spot_launch"),
        {"pipeline", "--out", dir + "/dds", "--domain", std::to_string(domain), "--lockstep",
         "--launch-dir", SPOT_BRIDGE_LAUNCH_DIR, "--kill", "planner:1.5"},
        dir + "/launch.log");
  Start(inproc, SPOT_PIPELINE_EXE, {"--out", dir + "/inproc", "--tracker", "gait"}, dir + "/inproc.log");
  ASSERT_EQ(inproc.wait(300), 0) << inproc.output();
  ASSERT_EQ(launch.wait(300), 0) << launch.output();
  const std::string out = launch.output();
  EXPECT_NE(out.find("[planner] "), std::string::npos);
  EXPECT_NE(out.find("planner (pid"), std::string::npos);
  EXPECT_NE(out.find("ended: signal 9"), std::string::npos) << out;
  EXPECT_NE(out.find("restarted planner"), std::string::npos) << out;
  const nlohmann::json s = ReadJson(dir + "/dds/summary.json"), r = ReadJson(dir + "/inproc/summary.json");
  ASSERT_TRUE(s.is_object() && r.is_object());
  EXPECT_EQ(s["success"], true);
  EXPECT_EQ(s["pipeline"]["arrived"], true);
  ASSERT_GE(s["processes"].size(), 5u);
  std::set<int> pids;
  for (const auto& p : s["processes"]) pids.insert(p["pid"].get<int>());
  EXPECT_GE(pids.size(), 5u);
  bool planner_restarted = false;
  for (const auto& p : s["processes"]) {
    if (p["name"] == "planner") planner_restarted = p["restarts"].get<int>() >= 1 && p["pids"].size() >= 2;
  }
  EXPECT_TRUE(planner_restarted);
  // Every process had its own DDS participant id, the restarted planner too (a restart on its
  // dead predecessor's id can stay deaf for good: spot_launch.cc, "Participant ids"), and the
  // restarted planner (it wrote the report: the killed one never did) got the terrain and planned.
  std::set<int> ids;
  std::size_t processes = 0;
  for (const auto& p : s["processes"]) {
    ASSERT_EQ(p["participant_ids"].size(), p["pids"].size()) << p.dump();
    for (const auto& id : p["participant_ids"]) ids.insert(id.get<int>());
    processes += p["pids"].size();
  }
  EXPECT_EQ(ids.size(), processes) << s["processes"].dump();
  // No node was left writing into a replaced shared-memory port when the run ended.
  EXPECT_EQ(s["dds"]["replaced_shm_ports"], nlohmann::json::array()) << s["dds"]["replaced_shm_ports"].dump();
  const nlohmann::json planner = ReadJson(dir + "/dds/nodes/planner.json");
  ASSERT_TRUE(planner.is_object()) << out;
  EXPECT_EQ(planner["exit_code"], 0) << planner.dump();
  EXPECT_EQ(planner["plan"]["status"], "optimal") << planner.dump();
  EXPECT_GE(planner["plan"]["plans"].get<int>(), 1);
  for (const auto& e : planner["dds"]) {
    if (e["topic"] == "/terrain") EXPECT_GE(e["samples"].get<int>(), 1) << planner.dump();
  }
  EXPECT_EQ(s["dds"]["robot"]["commands_rejected"], 0);
  // The robot's joint servo ran at 1 kHz (its physics step) and the controller answered every
  // sample of the 500 Hz control loop.
  EXPECT_DOUBLE_EQ(s["options"]["world"]["time_step"].get<double>(), 0.001);
  const nlohmann::json robot = ReadJson(dir + "/dds/nodes/robot.json"), ctl = ReadJson(dir + "/dds/nodes/controller.json");
  ASSERT_TRUE(robot.is_object() && ctl.is_object());
  EXPECT_DOUBLE_EQ(robot["servo_rate_hz"].get<double>(), 1000.0);
  EXPECT_GE(robot["control_rate_hz"].get<double>(), 250.0);
  const double sim_time = s["sim_time"];
  EXPECT_NEAR(robot["commands_accepted"].get<double>(), sim_time * robot["control_rate_hz"].get<double>(), 2.0);
  EXPECT_EQ(ctl["samples"], robot["commands_accepted"]);
  // The recorder ran and wrote the MCAP (read back by spot_bridge_mcap_readback).
  bool recorder = false;
  for (const auto& p : s["processes"]) recorder = recorder || (p["name"] == "recorder" && p["exit_code"] == 0);
  EXPECT_TRUE(recorder);
  EXPECT_TRUE(std::filesystem::exists(dir + "/dds/run.mcap"));
  ASSERT_EQ(s["footholds"].size(), r["footholds"].size());
  double worst = 0;
  for (std::size_t i = 0; i < r["footholds"].size(); ++i) {
    const double a = s["footholds"][i]["error"], b = r["footholds"][i]["error"];
    worst = std::max(worst, std::abs(a - b));
  }
  EXPECT_LT(worst, 0.01);
  std::printf("landing errors: DDS vs in-process differ by at most %.6f m over %zu footholds\n", worst,
              r["footholds"].size());
  for (const char* f : {"plan.json", "gait.json", "sim.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/dds/" + f)) << f;
  }
}

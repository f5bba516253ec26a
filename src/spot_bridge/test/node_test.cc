// The nodes as processes on a random domain (shared memory + UDP on 127.0.0.1).
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <spot_gcs_msgs/msg/FootstepPlanPubSubTypes.h>
#include <spot_gcs_msgs/msg/JointCommandPubSubTypes.h>
#include <spot_gcs_msgs/msg/ReferenceTrajectoryPubSubTypes.h>
#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <spot_kinematics/model.h>
#include <terrain_io/terrain_generator.h>

#include "convert.h"
#include "dds.h"
#include "shm_ports.h"
#include "test_util.h"

using namespace spot_bridge;
using namespace spot_bridge_test;

namespace {
std::vector<std::string> NodeArgs(int domain, const std::string& report) {
  return {"--domain", std::to_string(domain), "--transport", "shm", "--report", report};
}
std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
}  // namespace

TEST(Nodes, LateJoinerGetsTerrainAndPlan) {
  // Terrain and planner publish latched; a subscriber that joins 1 s after the plan was
  // published still gets both (RELIABLE + TRANSIENT_LOCAL).
  const std::string dir = TestDir("late_joiner");
  const int domain = RandomDomain();
  Child terrain, planner;
  // The terrain is published again after 3 s (a new version): the planner plans again.
  Start(terrain, Node("spot_terrain_node"), std::vector<std::string>{"--republish-after", "3"} + NodeArgs(domain, dir + "/terrain.json"),
        dir + "/terrain.log");
  Start(planner, Node("spot_planner_node"), std::vector<std::string>{"--out", dir} + NodeArgs(domain, dir + "/planner.json"),
        dir + "/planner.log");
  // Wait for the plan file (written after the plan was published), then 1 s more.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!std::filesystem::exists(dir + "/plan.json") && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(std::filesystem::exists(dir + "/plan.json")) << planner.output();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  ParticipantOptions o;
  o.domain = domain;
  o.name = "late_joiner";
  Participant p(o);
  Reader<spot_gcs_msgs::msg::SteppingStonesPubSubType> terrain_in(p, "/terrain", Qos::kLatched);
  Reader<spot_gcs_msgs::msg::FootstepPlanPubSubType> plan_in(p, "/footstep_plan", Qos::kLatched);
  spot_gcs_msgs::msg::SteppingStones tm;
  spot_gcs_msgs::msg::FootstepPlan pm;
  ASSERT_TRUE(terrain_in.take(tm, std::chrono::seconds(10)));
  ASSERT_TRUE(plan_in.take(pm, std::chrono::seconds(10)));
  EXPECT_EQ(FromMsg(tm).stones.size(), terrain_io::DefaultTerrain().stones.size());
  EXPECT_EQ(pm.status(), "optimal");
  ASSERT_GE(pm.steps().size(), 2u);
  EXPECT_EQ(pm.steps()[0].moved(), "none");
  // The published plan is the plan file's.
  const nlohmann::json plan_file = ReadJson(dir + "/plan.json");
  ASSERT_TRUE(plan_file.is_object());
  EXPECT_NEAR(plan_file["cost"].get<double>(), pm.cost(), 1e-12);
  // Re-planning on the new terrain version (published 3 s after the terrain node started).
  const auto replan_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (planner.output().find("planner: plan 2:") == std::string::npos && std::chrono::steady_clock::now() < replan_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  EXPECT_EQ(planner.stop(), 0) << planner.output();
  EXPECT_EQ(terrain.stop(), 0) << terrain.output();
  const nlohmann::json rep = ReadJson(dir + "/planner.json");
  ASSERT_TRUE(rep.is_object());
  EXPECT_EQ(rep["plan"]["status"], "optimal");
  EXPECT_EQ(rep["plan"]["plans"], 2) << planner.output();
}

TEST(Nodes, RobotRejectsAndCountsBadCommandsAndHoldsADampedStand) {
  // terrain -> planner -> trajectory nodes make the reference; this test is the controller of a
  // lockstep robot: for each of its first 40 sensor samples it sends a NaN command, a
  // malformed one (11 positions) and then a valid one (hold the measured joints). The robot
  // steps once per valid command, rejects and counts the 80 others. Then a realtime robot
  // without any controller: its watchdog holds the damped stand after 50 ms.
  const std::string dir = TestDir("robot_commands");
  const int domain = RandomDomain();
  Child terrain, planner, trajectory, robot;
  Start(terrain, Node("spot_terrain_node"), NodeArgs(domain, dir + "/terrain.json"), dir + "/terrain.log");
  Start(planner, Node("spot_planner_node"), NodeArgs(domain, dir + "/planner.json"), dir + "/planner.log");
  Start(trajectory, Node("spot_trajectory_node"), NodeArgs(domain, dir + "/trajectory.json"), dir + "/trajectory.log");
  Start(robot, Node("spot_robot_node"), std::vector<std::string>{"--lockstep", "--lockstep-timeout", "30"} +
                                            NodeArgs(domain, dir + "/robot.json"), dir + "/robot.log");
  ParticipantOptions o;
  o.domain = domain;
  o.name = "test_controller";
  Participant p(o);
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
  Reader<sensor_msgs::msg::JointStatePubSubType> js_in(p, "/joint_states", Qos::kStream);
  Writer<spot_gcs_msgs::msg::JointCommandPubSubType> cmd_out(p, "/joint_command", Qos::kStream);
  sensor_msgs::msg::JointState js;
  spot_gcs_msgs::msg::JointCommand good, nan, shorter;
  std::vector<long long> stamps;
  for (int i = 0; i < 40; ++i) {
    ASSERT_TRUE(js_in.take(js, std::chrono::seconds(30))) << "no sample " << i << "\n" << robot.output();
    stamps.push_back(Nanoseconds(js.header().stamp()));
    spot_control::JointCommand c;
    for (int j = 0; j < 12; ++j) c.q(j) = js.position()[static_cast<std::size_t>(j)];
    c.kp.setConstant(2000);
    c.kd.setConstant(100);
    ToMsg(c, 0.0, model, good);
    good.header().stamp(js.header().stamp());
    nan = good;
    nan.velocity()[3] = std::numeric_limits<double>::quiet_NaN();
    shorter = good;
    shorter.position().pop_back();
    ASSERT_TRUE(cmd_out.write(nan));
    ASSERT_TRUE(cmd_out.write(shorter));
    ASSERT_TRUE(cmd_out.write(good));
  }
  // One sample per valid command: one control period (500 Hz: two 1 ms servo steps) apart.
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_EQ(stamps[i] - stamps[i - 1], 2000000) << i;
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  robot.stop();
  const nlohmann::json rep = ReadJson(dir + "/robot.json");
  ASSERT_TRUE(rep.is_object()) << robot.output();
  EXPECT_EQ(rep["commands_rejected"], 80);
  EXPECT_EQ(rep["commands_accepted"], 40);
  EXPECT_DOUBLE_EQ(rep["servo_rate_hz"].get<double>(), 1000.0);
  EXPECT_EQ(rep["servo_steps_per_command"], 2);
  EXPECT_NE(robot.output().find("not finite"), std::string::npos);

  Child rt;
  Start(rt, Node("spot_robot_node"), std::vector<std::string>{"--realtime"} + NodeArgs(domain, dir + "/robot_rt.json"),
        dir + "/robot_rt.log");
  // Wait until the realtime robot's clock passed 1 s (its own samples: the lockstep robot's
  // last one may still be unread), then stop it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(40);
  double t_rt = 0.0;
  while (t_rt < 1.0 && std::chrono::steady_clock::now() < deadline) {
    if (js_in.take(js, std::chrono::milliseconds(100))) t_rt = FromTime(js.header().stamp());
  }
  ASSERT_GE(t_rt, 1.0) << rt.output();
  rt.stop();
  const nlohmann::json rt_rep = ReadJson(dir + "/robot_rt.json");
  ASSERT_TRUE(rt_rep.is_object()) << rt.output();
  EXPECT_EQ(rt_rep["watchdog_trips"], 1);
  EXPECT_GT(rt_rep["watchdog_steps"].get<long>(), 900);  // 1 kHz servo steps in the stand
  EXPECT_EQ(rt_rep["commands_accepted"], 0);
  EXPECT_NE(rt.output().find("damped stand"), std::string::npos);
  for (Child* c : {&trajectory, &planner, &terrain}) EXPECT_EQ(c->stop(), 0) << c->output();
}

TEST(Nodes, TerrainFromAnOctomapScene) {
  // An OctoMap of a 3 x 6 grid (as scripts/demo_octomap makes it) -> the terrain node's stones
  // are octomap_to_terrain's (same defaults): same count, names and heights.
  const std::string dir = TestDir("octomap");
  const std::string bin = std::string(TERRAIN_IO_BIN) + "/";
  Child gen, vox, ref;
  Start(gen, bin + "terrain_gen", {"--kind", "grid", "--rows", "3", "--cols", "6", "--stone-size", "0.36", "--gap", "0.03",
                                   "--rotation-deg", "10", "--heights", "0.1", "--seed", "2", "--out", dir + "/src.json"},
        dir + "/gen.log");
  ASSERT_EQ(gen.wait(), 0) << gen.output();
  Start(vox, bin + "terrain_to_octomap", {"--terrain", dir + "/src.json", "--out", dir + "/scene.bt", "--resolution", "0.02"},
        dir + "/vox.log");
  ASSERT_EQ(vox.wait(), 0) << vox.output();
  const std::vector<std::string> sg = {"--start-left", "0,0.05", "--start-right", "0,-0.05", "--goal", "1.77,-0.75,2.13,0.75"};
  Start(ref, bin + "octomap_to_terrain", std::vector<std::string>{"--in", dir + "/scene.bt", "--out", dir + "/ref.json"} + sg,
        dir + "/ref.log");
  ASSERT_EQ(ref.wait(), 0) << ref.output();
  const nlohmann::json want = ReadJson(dir + "/ref.json");
  ASSERT_TRUE(want.is_object());
  const int domain = RandomDomain();
  Child terrain;
  Start(terrain, Node("spot_terrain_node"), std::vector<std::string>{"--octomap", dir + "/scene.bt"} + sg +
                                                NodeArgs(domain, dir + "/terrain.json"), dir + "/terrain.log");
  ParticipantOptions o;
  o.domain = domain;
  Participant p(o);
  Reader<spot_gcs_msgs::msg::SteppingStonesPubSubType> in(p, "/terrain", Qos::kLatched);
  spot_gcs_msgs::msg::SteppingStones tm;
  ASSERT_TRUE(in.take(tm, std::chrono::seconds(20))) << terrain.output();
  ASSERT_EQ(tm.stones().size(), want["stones"].size());
  for (std::size_t i = 0; i < tm.stones().size(); ++i) {
    EXPECT_EQ(tm.stones()[i].name(), want["stones"][i]["name"].get<std::string>());
  }
  EXPECT_EQ(terrain.stop(), 0) << terrain.output();
  // A bad scene: exit 2 naming the file.
  Child bad;
  std::ofstream(dir + "/bad.bt") << "not an octomap\n";
  Start(bad, Node("spot_terrain_node"), std::vector<std::string>{"--octomap", dir + "/bad.bt"} + sg +
                                            NodeArgs(domain, dir + "/bad.json"), dir + "/bad.log");
  EXPECT_EQ(bad.wait(), 2);
  EXPECT_NE(bad.output().find("bad.bt"), std::string::npos) << bad.output();
}

// True while pid is a live process (a zombie, waiting for a reaper that may never come in a
// container, counts as ended).
static bool Alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return false;
  const auto paren = line.rfind(')');
  return paren != std::string::npos && paren + 2 < line.size() && line[paren + 2] != 'Z';
}

// A node started by a parent that then dies by SIGKILL (as a kill -9'd spot_launch): with
// --exit-with-parent it ends within seconds; without, it keeps waiting for its input.
TEST(Nodes, ExitWithParentEndsTheNodeWhenItsParentIsKilled) {
  const std::string dir = TestDir("exit_with_parent");
  for (const bool flag : {true, false}) {
    SCOPED_TRACE(flag ? "--exit-with-parent" : "without --exit-with-parent");
    const std::string pid_file = dir + (flag ? "/with.pid" : "/without.pid");
    const std::string node = Node("spot_planner_node") + " --domain " + std::to_string(RandomDomain()) +
                             " --wait-timeout 60" + (flag ? " --exit-with-parent" : "");
    Child parent;  // a shell that starts the node in the background, then waits
    Start(parent, "/bin/sh", {"-c", node + " & echo $! > " + pid_file + "; sleep 60"}, dir + "/parent.log");
    pid_t pid = -1;
    for (int i = 0; i < 500 && pid <= 0; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      std::ifstream f(pid_file);
      if (!(f >> pid)) pid = -1;
    }
    ASSERT_GT(pid, 0) << "no pid from the shell";
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    // Still running (a rejected option would have ended it already).
    ASSERT_TRUE(Alive(pid)) << "the node ended before its parent did";
    kill(parent.pid, SIGKILL);
    parent.wait(5.0);
    bool ended = false;
    for (int i = 0; i < 100 && !ended; ++i) {  // up to 10 s
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      ended = !Alive(pid);
    }
    EXPECT_EQ(ended, flag);
    if (Alive(pid)) kill(pid, SIGKILL);
  }
}

TEST(Nodes, RobotRefusesAControlRateThatIsNotWholeServoSteps) {
  // 300 Hz on the 1 kHz servo is 3.33 steps per command: exit 2 with the reason, before any DDS.
  // 250 Hz on a 2 ms step is 2 steps: accepted (it then waits for a terrain; stopped).
  const std::string dir = TestDir("robot_rate");
  Child bad, good;
  Start(bad, Node("spot_robot_node"), {"--control-rate", "300", "--domain", std::to_string(RandomDomain())},
        dir + "/bad.log");
  EXPECT_EQ(bad.wait(), 2);
  EXPECT_NE(bad.output().find("not a whole number"), std::string::npos) << bad.output();
  Start(good, Node("spot_robot_node"),
        {"--control-rate", "250", "--time-step", "0.002", "--domain", std::to_string(RandomDomain()), "--wait-timeout", "30"},
        dir + "/good.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_EQ(good.wait(0.01), -1) << good.output();  // still running: waiting for /terrain
  good.stop();
}

namespace {
bool WaitForOutput(const Child& c, const std::string& text, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (c.output().find(text) == std::string::npos) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

// The terrain node (participant id 0) and a /terrain subscriber (id 1) whose discovery or data
// receive thread is blocked in a callback when it is SIGKILLed (spot_bridge_stall_node). Then a
// planner (--once) on the dead subscriber's id, the one Fast DDS picks by itself (the lowest
// free), and one on a fresh id, the one spot_launch gives a restarted node.
void KillWhileBusyThenStartPlanners(const std::string& kind) {
  const std::string dir = TestDir("restart_" + kind);
  const int domain = RandomDomain();
  Child terrain, stall;
  Start(terrain, Node("spot_terrain_node"), std::vector<std::string>{"--participant-id", "0"} + NodeArgs(domain, dir + "/terrain.json"),
        dir + "/terrain.log");
  Start(stall, Node("spot_bridge_stall_node"),
        {"--stall", kind, "--domain", std::to_string(domain), "--transport", "shm", "--participant-id", "1"}, dir + "/stall.log");
  ASSERT_TRUE(WaitForOutput(stall, "stalled in " + kind, 60)) << stall.output();
  kill(stall.pid, SIGKILL);
  ASSERT_EQ(stall.wait(10), 128 + SIGKILL);
  // On the dead one's ports: the terrain node still writes into the old port segment that the
  // newcomer's Fast DDS replaced, it never hears the terrain (exit 4). If this passes, the
  // fault was not set up (or Fast DDS learnt to recover): the check below would prove nothing.
  Child same;
  Start(same, Node("spot_planner_node"),
        std::vector<std::string>{"--once", "--wait-timeout", "10", "--participant-id", "1"} + NodeArgs(domain, dir + "/same.json"),
        dir + "/same.log");
  // spot_launch's check sees it: the terrain node maps the replaced segment of the port that
  // was being processed (id 1's discovery port 7412 + 250 domain, data port 7413 + 250 domain)
  // while the newcomer owns the port.
  const std::string port = "/dev/shm/fastrtps_port" + std::to_string(7400 + 250 * domain + (kind == "discovery" ? 12 : 13));
  bool seen = false;
  for (int i = 0; i < 400 && !seen && same.pid > 0; ++i) {
    const std::vector<std::string> replaced = ReplacedShmPorts(terrain.pid);
    seen = std::find(replaced.begin(), replaced.end(), port) != replaced.end();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(seen) << port;
  EXPECT_EQ(same.wait(120), 4) << "a planner on the ports of the node killed with its " << kind
                               << " thread busy got the terrain:\n" << same.output();
  // Its owner gone, the old mapping is harmless and no longer reported.
  EXPECT_EQ(ReplacedShmPorts(terrain.pid), std::vector<std::string>{});
  // On a fresh id: it gets the terrain and plans.
  Child fresh;
  Start(fresh, Node("spot_planner_node"),
        std::vector<std::string>{"--once", "--wait-timeout", "30", "--participant-id", "2", "--out", dir} +
            NodeArgs(domain, dir + "/fresh.json"),
        dir + "/fresh.log");
  EXPECT_EQ(fresh.wait(180), 0) << fresh.output();
  EXPECT_TRUE(std::filesystem::exists(dir + "/plan.json"));
  EXPECT_EQ(terrain.stop(), 0) << terrain.output();
}
}  // namespace

// Why spot_launch gives every restarted node a fresh participant id (spot_launch.cc,
// "Participant ids"): the two ways a SIGKILL leaves a shared-memory port that Fast DDS 2.9 never
// repairs, made deterministic (the launch test hit them about once in six runs).
TEST(Restart, KilledWhileProcessingDiscoveryItsIdIsDeafAFreshIdHears) {
  KillWhileBusyThenStartPlanners("discovery");
}

TEST(Restart, KilledWhileProcessingDataItsIdIsDeafAFreshIdHears) {
  KillWhileBusyThenStartPlanners("data");
}

// The replays of the launch run (spot_bridge_launch_pipeline's folder): spot_launch's own
// DIR/replay.html, and the one spot_mcap_replay rebuilds from DIR/run.mcap alone, whose log must
// be the run's (same rows and values as DIR/sim.csv). spot_bridge_{launch,mcap}_replay_browser
// then open both pages in headless Chromium.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "mcap_reader.h"
#include "mcap_writer.h"
#include "test_util.h"

using namespace spot_bridge_test;

namespace {
const std::string kRun = std::string(SPOT_BRIDGE_TEST_OUT) + "/launch/dds";

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> out;
  for (std::string l; std::getline(f, l);) {
    if (!l.empty()) out.push_back(l);
  }
  return out;
}
std::vector<double> Numbers(const std::string& line) {
  std::vector<double> v;
  std::istringstream s(line);
  for (std::string c; std::getline(s, c, ',');) v.push_back(std::strtod(c.c_str(), nullptr));
  return v;
}
std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
}  // namespace

TEST(Replay, TheLaunchRunHasItsReplay) {
  for (const char* f : {"replay.html", "terrain.json", "plan.json", "sim.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(kRun + "/" + f)) << f;
  }
  EXPECT_GT(std::filesystem::file_size(kRun + "/replay.html"), 100000u);
}

TEST(Replay, FromTheRunsMcapAloneWithTheRunsLog) {
  const std::string out = std::string(SPOT_BRIDGE_TEST_OUT) + "/launch/mcap_replay";
  std::filesystem::remove_all(out);
  Child c;
  Start(c, Node("spot_mcap_replay"), {kRun + "/run.mcap", "--out", out}, std::string(SPOT_BRIDGE_TEST_OUT) + "/launch/mcap_replay.log");
  ASSERT_EQ(c.wait(120), 0) << c.output();
  EXPECT_NE(c.output().find("samples"), std::string::npos) << c.output();
  for (const char* f : {"replay.html", "terrain.json", "plan.json", "sim.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  }
  // The log: as many samples as the run's sim.csv, the same columns and values.
  const auto a = Lines(kRun + "/sim.csv"), b = Lines(out + "/sim.csv");
  ASSERT_GT(a.size(), 1000u);
  ASSERT_EQ(b.size(), a.size());
  EXPECT_EQ(b[0], a[0]);
  std::size_t differ = 0;
  for (std::size_t i = 1; i < a.size(); ++i) {
    const auto x = Numbers(a[i]), y = Numbers(b[i]);
    ASSERT_EQ(x.size(), y.size()) << "line " << i + 1;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (!(x[k] == y[k] || (std::isnan(x[k]) && std::isnan(y[k])))) ++differ;
    }
  }
  EXPECT_EQ(differ, 0u);
  std::printf("replay from run.mcap: %zu log samples, as the run's sim.csv\n", b.size() - 1);
  // The outcome, the terrain and the plan are the run's.
  const nlohmann::json s = ReadJson(kRun + "/summary.json"), r = ReadJson(out + "/summary.json");
  ASSERT_TRUE(s.is_object() && r.is_object());
  EXPECT_EQ(r["status"], s["status"]);
  EXPECT_EQ(r["footholds"], s["footholds"]);
  EXPECT_EQ(Slurp(out + "/terrain.json"), Slurp(kRun + "/terrain.json"));
  const nlohmann::json pa = ReadJson(kRun + "/plan.json"), pb = ReadJson(out + "/plan.json");
  ASSERT_TRUE(pa.is_object() && pb.is_object());
  ASSERT_EQ(pb["steps"].size(), pa["steps"].size());
  for (std::size_t i = 0; i < pa["steps"].size(); ++i) {
    for (const char* k : {"left", "right", "left_z", "right_z", "moved", "left_stone", "right_stone"}) {
      EXPECT_EQ(pb["steps"][i][k], pa["steps"][i][k]) << "step " << i << " " << k;
    }
  }
}

TEST(Replay, BadRecordingsAreRefusedByName) {
  const std::string dir = TestDir("mcap_replay_bad");
  // A recording cut in half, a file that is no MCAP, an MCAP without the robot's record.
  const std::string whole = Slurp(kRun + "/run.mcap");
  ASSERT_GT(whole.size(), 1000u);
  std::ofstream(dir + "/cut.mcap", std::ios::binary) << whole.substr(0, whole.size() / 2);
  std::ofstream(dir + "/text.mcap") << "not an mcap\n";
  spot_bridge::McapWriter w("test");
  const auto s = w.AddSchema("rosgraph_msgs/msg/Clock", "ros2msg", spot_bridge::Ros2MsgSchema("rosgraph_msgs/msg/Clock"));
  const auto ch = w.AddChannel(s, "/clock", "cdr");
  const std::uint8_t cdr[12] = {0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
  w.AddMessage(ch, 1, 1, cdr, sizeof cdr);
  w.close(dir + "/no_record.mcap");
  // /terrain whose bytes are not a SteppingStones.
  spot_bridge::McapWriter w2("test");
  const auto s2 = w2.AddSchema("spot_gcs_msgs/msg/SteppingStones", "ros2msg", spot_bridge::Ros2MsgSchema("spot_gcs_msgs/msg/SteppingStones"));
  const auto ch2 = w2.AddChannel(s2, "/terrain", "cdr");
  w2.AddMessage(ch2, 1, 1, cdr, 6);
  w2.close(dir + "/bad_terrain.mcap");
  // The run's own /terrain only: no robot record.
  const spot_bridge::McapFile run = spot_bridge::ReadMcapFile(kRun + "/run.mcap");
  const auto terrain = run.OnTopic("/terrain");
  ASSERT_FALSE(terrain.empty());
  spot_bridge::McapWriter w3("test");
  const auto s3 = w3.AddSchema("spot_gcs_msgs/msg/SteppingStones", "ros2msg", spot_bridge::Ros2MsgSchema("spot_gcs_msgs/msg/SteppingStones"));
  w3.AddMessage(w3.AddChannel(s3, "/terrain", "cdr"), 1, 1, terrain.back()->data.data(), terrain.back()->data.size());
  w3.close(dir + "/terrain_only.mcap");
  struct Case {
    std::string file, says;
  };
  for (const Case& k : {Case{dir + "/missing.mcap", "cannot be read"}, Case{dir + "/cut.mcap", "magic"},
                        Case{dir + "/text.mcap", "not an MCAP"}, Case{dir + "/no_record.mcap", "no message on /terrain"},
                        Case{dir + "/bad_terrain.mcap", "does not decode"},
                        Case{dir + "/terrain_only.mcap", "no message on /sim/run_record"}}) {
    Child c;
    const std::string out = dir + "/out_" + std::filesystem::path(k.file).stem().string();
    Start(c, Node("spot_mcap_replay"), {k.file, "--out", out}, out + ".log");
    EXPECT_EQ(c.wait(60), 2) << k.file << ": " << c.output();
    EXPECT_NE(c.output().find(k.says), std::string::npos) << c.output();
    EXPECT_NE(c.output().find(k.file), std::string::npos) << c.output();
    EXPECT_FALSE(std::filesystem::exists(out + "/replay.html")) << k.file;
  }
}

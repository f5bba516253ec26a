// The MCAP writer's layout against the spec, and rosbag2's schema text. (The npm MCAP and CDR
// libraries read a whole recorded run back in spot_bridge_mcap_readback.)
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "convert.h"
#include "mcap_reader.h"
#include "mcap_writer.h"

using namespace spot_bridge;

namespace {
std::uint64_t le(const std::string& s, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
  return v;
}
}  // namespace

TEST(Mcap, RecordsFollowTheSpec) {
  McapWriter w("test");
  const auto s = w.AddSchema("rosgraph_msgs/msg/Clock", "ros2msg", Ros2MsgSchema("rosgraph_msgs/msg/Clock"));
  EXPECT_EQ(w.AddSchema("rosgraph_msgs/msg/Clock", "ros2msg", "x"), s);  // once per name
  const auto c = w.AddChannel(s, "/clock", "cdr", {{"offered_qos_profiles", OfferedQosYaml(false, 10)}});
  const std::uint8_t cdr[12] = {0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
  w.AddMessage(c, 2000, 1500, cdr, sizeof cdr);
  w.AddMessage(c, 1000, 900, cdr, sizeof cdr);
  const std::string f = w.finish();
  ASSERT_GT(f.size(), 16u);
  EXPECT_EQ(f.substr(0, 8), std::string("\x89MCAP0\r\n", 8));
  EXPECT_EQ(f.substr(f.size() - 8), std::string("\x89MCAP0\r\n", 8));
  // Header first: opcode 1, profile "ros2".
  EXPECT_EQ(static_cast<unsigned char>(f[8]), 0x01);
  EXPECT_EQ(le(f, 17, 4), 4u);
  EXPECT_EQ(f.substr(21, 4), "ros2");
  // Walk every record from the header to the footer: lengths chain exactly.
  std::size_t at = 8;
  std::vector<int> ops;
  while (at < f.size() - 8) {
    ops.push_back(static_cast<unsigned char>(f[at]));
    at += 9 + le(f, at + 1, 8);
  }
  EXPECT_EQ(at, f.size() - 8);
  // Header, Schema, Channel, 2 Messages, DataEnd, summary: Schema, Channel, Statistics, 3
  // SummaryOffsets, Footer.
  const std::vector<int> want = {0x01, 0x03, 0x04, 0x05, 0x05, 0x0F, 0x03, 0x04, 0x0B, 0x0E, 0x0E, 0x0E, 0x02};
  EXPECT_EQ(ops, want);
  // Footer: summary_start points at the summary's first record (a Schema).
  const std::size_t footer = f.size() - 8 - (9 + 20);
  ASSERT_EQ(static_cast<unsigned char>(f[footer]), 0x02);
  const std::uint64_t summary_start = le(f, footer + 9, 8), offsets_start = le(f, footer + 17, 8);
  EXPECT_EQ(static_cast<unsigned char>(f[summary_start]), 0x03);
  EXPECT_EQ(static_cast<unsigned char>(f[offsets_start]), 0x0E);
  // Statistics: 2 messages, 1 schema, 1 channel, start 1000, end 2000.
  std::size_t st = summary_start;
  while (static_cast<unsigned char>(f[st]) != 0x0B) st += 9 + le(f, st + 1, 8);
  EXPECT_EQ(le(f, st + 9, 8), 2u);
  EXPECT_EQ(le(f, st + 17, 2), 1u);
  EXPECT_EQ(le(f, st + 19, 4), 1u);
  EXPECT_EQ(le(f, st + 35, 8), 1000u);
  EXPECT_EQ(le(f, st + 43, 8), 2000u);
}

TEST(Mcap, Ros2SchemaCarriesEachDependencyOnce) {
  const std::string s = Ros2MsgSchema("nav_msgs/msg/Odometry");
  const std::string sep = std::string(80, '=') + "\n";
  EXPECT_EQ(s.rfind("std_msgs/Header header", 0), 0u);  // the type's own .msg first
  for (const char* dep : {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/PoseWithCovariance",
                          "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
                          "geometry_msgs/TwistWithCovariance", "geometry_msgs/Twist", "geometry_msgs/Vector3"}) {
    const std::string m = sep + "MSG: " + dep + "\n";
    const auto first = s.find(m);
    EXPECT_NE(first, std::string::npos) << dep;
    EXPECT_EQ(s.find(m, first + 1), std::string::npos) << dep << " twice";
  }
  EXPECT_THROW(Ros2MsgSchema("sensor_msgs/msg/Nope"), std::invalid_argument);
}

TEST(Mcap, ReaderReadsWhatTheWriterWrites) {
  McapWriter w("test");
  const auto s = w.AddSchema("rosgraph_msgs/msg/Clock", "ros2msg", Ros2MsgSchema("rosgraph_msgs/msg/Clock"));
  const auto a = w.AddChannel(s, "/clock", "cdr", {{"offered_qos_profiles", OfferedQosYaml(false, 10)}});
  const auto b = w.AddChannel(s, "/other", "cdr");
  const std::uint8_t one[5] = {0, 1, 0, 0, 7}, two[3] = {9, 8, 7};
  w.AddMessage(a, 2000, 1500, one, sizeof one);
  w.AddMessage(b, 2100, 1600, two, sizeof two);
  w.AddMessage(a, 3000, 2500, two, sizeof two);
  const std::string bytes = w.finish();
  const McapFile f = ParseMcap(bytes, "t.mcap");
  EXPECT_EQ(f.profile, "ros2");
  ASSERT_EQ(f.schemas.size(), 1u);
  EXPECT_EQ(f.schemas.at(s).name, "rosgraph_msgs/msg/Clock");
  EXPECT_EQ(f.schemas.at(s).data, Ros2MsgSchema("rosgraph_msgs/msg/Clock"));
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.channels.at(a).metadata.at("offered_qos_profiles"), OfferedQosYaml(false, 10));
  ASSERT_EQ(f.messages.size(), 3u);  // the summary's records repeat no message
  const auto clock = f.OnTopic("/clock");
  ASSERT_EQ(clock.size(), 2u);
  EXPECT_EQ(clock[0]->log_time, 2000u);
  EXPECT_EQ(clock[0]->publish_time, 1500u);
  EXPECT_EQ(clock[0]->data, std::vector<std::uint8_t>(one, one + 5));
  EXPECT_EQ(clock[1]->data, std::vector<std::uint8_t>(two, two + 3));
  EXPECT_TRUE(f.OnTopic("/none").empty());
  // Cut short, no magic, a record running past the end: McapError naming the file.
  for (const std::string& bad : {bytes.substr(0, bytes.size() / 2), std::string("not an mcap file at all"),
                                 bytes.substr(0, 8) + std::string("\x05\xff\xff\xff\x00\x00\x00\x00\x00", 9) + bytes.substr(bytes.size() - 8)}) {
    try {
      (void)ParseMcap(bad, "bad.mcap");
      ADD_FAILURE() << "accepted a bad file of " << bad.size() << " bytes";
    } catch (const McapError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.mcap"), std::string::npos) << e.what();
    }
  }
}

TEST(Mcap, RunRecordCarriesTheLogExactly) {
  const std::string csv = "t,x,contact_front_left,ref_x\n0,0.235713731,1,nan\n0.01,-8.96639013e-06,0,1.5\n";
  const spot_gcs_msgs::msg::RunRecord m = ToRunRecord(csv, "{\"status\": \"arrived\"}\n", 80.2);
  EXPECT_EQ(m.rows(), 2u);
  ASSERT_EQ(m.columns().size(), 4u);
  EXPECT_EQ(m.columns()[3], "ref_x");
  EXPECT_EQ(m.values()[1], 0.235713731);
  EXPECT_TRUE(std::isnan(m.values()[3]));
  EXPECT_EQ(RunRecordCsv(m), csv);  // spot_sim's 9 significant digits, byte for byte
  EXPECT_THROW(ToRunRecord("t,x\n0,1\n0.01\n", "{}", 0), std::invalid_argument);      // a short row
  EXPECT_THROW(ToRunRecord("t,x\n0,1,2\n", "{}", 0), std::invalid_argument);          // a long one
  EXPECT_THROW(ToRunRecord("t,x\n0,abc\n", "{}", 0), std::invalid_argument);          // not a number
  spot_gcs_msgs::msg::RunRecord bad = m;
  bad.values().pop_back();
  EXPECT_THROW((void)RunRecordCsv(bad), std::invalid_argument);
}

// spot_recorder_node: every topic of the pipeline -> one MCAP file as rosbag2 writes it (ROS
// topic names, schemas "pkg/msg/Type" in ros2msg, messages as received CDR, channel metadata
// offered_qos_profiles). The topics are the pipeline's (the table below: a DDS reader per
// topic, subscribed with the raw type under the topic's ROS 2 type name, so nothing is
// deserialized). log_time is the reception time, publish_time the writer's source timestamp.
//   spot_recorder_node --out run.mcap [--decimate N] [--domain N] [--transport ..] [--report F]
// --decimate N keeps every N-th sample of the control-rate streams (500 Hz) (/joint_states, /imu,
// /foot_contacts, /joint_command, /controller/odometry, /clock), 1: all; latched topics are all
// kept. The file is written when the node is stopped (SIGINT/SIGTERM), atomically.
// Exit 0 written, 2 bad option, 1 internal error (the file could not be written).
#include <chrono>
#include <memory>
#include <optional>
#include <thread>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spot_io/file.h>

#include "mcap_writer.h"
#include "node_common.h"
#include "raw_type.h"

using namespace spot_bridge;
using namespace eprosima::fastdds::dds;

namespace {
struct TopicSpec {
  const char* topic;
  const char* type;  // pkg/msg/Type
  bool latched;
  bool stream;       // a control-rate stream (500 Hz; decimated)
};
constexpr TopicSpec kTopics[] = {
    {"/terrain", "spot_gcs_msgs/msg/SteppingStones", true, false},
    {"/footstep_plan", "spot_gcs_msgs/msg/FootstepPlan", true, false},
    {"/plan/front_left_path", "nav_msgs/msg/Path", true, false},
    {"/plan/front_right_path", "nav_msgs/msg/Path", true, false},
    {"/reference", "spot_gcs_msgs/msg/ReferenceTrajectory", true, false},
    {"/reference/joint_trajectory", "trajectory_msgs/msg/JointTrajectory", true, false},
    {"/joint_states", "sensor_msgs/msg/JointState", false, true},
    {"/imu", "sensor_msgs/msg/Imu", false, true},
    {"/foot_contacts", "spot_gcs_msgs/msg/FootContacts", false, true},
    {"/joint_command", "spot_gcs_msgs/msg/JointCommand", false, true},
    {"/controller/odometry", "nav_msgs/msg/Odometry", false, true},
    {"/odom", "nav_msgs/msg/Odometry", false, false},
    {"/clock", "rosgraph_msgs/msg/Clock", false, true},
    {"/sim/run_record", "spot_gcs_msgs/msg/RunRecord", true, false},
};
std::string DdsTypeName(const std::string& ros) {  // pkg/msg/T -> pkg::msg::dds_::T_
  const auto a = ros.find('/'), b = ros.rfind('/');
  return ros.substr(0, a) + "::msg::dds_::" + ros.substr(b + 1) + "_";
}
std::uint64_t NowNs() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                        std::chrono::system_clock::now().time_since_epoch()).count());
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"spot_recorder_node: the pipeline's topics -> MCAP (rosbag2's conventions)"};
  NodeCommon c;
  std::string out;
  int decimate = 1;
  AddCommonOptions(app, c);
  app.add_option("--out", out, "the MCAP file")->required();
  app.add_option("--decimate", decimate, "keep every N-th sample of the control-rate (500 Hz) streams, [1, 1000]")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  try {
    app.parse(argc, argv);
    spot_io::CheckOutputs({{"--out", out}});
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "recorder: %s\n", e.what());
    return 2;
  }
  InstallStopHandlers();
  NodeReport report("recorder", c.report);
  try {
    Participant p(MakeParticipantOptions(c, "recorder"));
    McapWriter mcap("spot_bridge recorder");
    struct Sub {
      const TopicSpec* spec;
      DataReader* reader;
      std::uint16_t channel;
      std::uint64_t seen = 0, kept = 0;
    };
    std::vector<Sub> subs;
    for (const TopicSpec& t : kTopics) {
      TypeSupport ts(new RawPubSubType(DdsTypeName(t.type)));
      Topic* topic = p.topic(t.topic, ts);
      DataReader* r = p.subscriber()->create_datareader(topic, spot_bridge::ReaderQos(t.latched ? Qos::kLatched : Qos::kStream));
      if (!r) throw std::runtime_error(std::string("cannot subscribe to ") + t.topic);
      const std::uint16_t schema = mcap.AddSchema(t.type, "ros2msg", Ros2MsgSchema(t.type));
      const std::uint16_t ch = mcap.AddChannel(schema, t.topic, "cdr",
                                               {{"offered_qos_profiles", OfferedQosYaml(t.latched, t.latched ? 1 : 10)}});
      subs.push_back({&t, r, ch});
    }
    RawSample sample;
    SampleInfo info;
    // Until stopped, then 0.3 s more for what is still in flight.
    std::optional<std::chrono::steady_clock::time_point> drain_until;
    for (;;) {
      if (g_stop.load() && !drain_until) drain_until = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
      if (drain_until && std::chrono::steady_clock::now() > *drain_until) break;
      bool any = false;
      for (Sub& s : subs) {
        while (s.reader->take_next_sample(&sample, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
          if (!info.valid_data) continue;
          any = true;
          if (s.spec->stream && (s.seen++ % static_cast<std::uint64_t>(decimate)) != 0) continue;
          const auto& st = info.source_timestamp;
          const std::uint64_t pub = static_cast<std::uint64_t>(st.seconds()) * 1000000000ULL + st.nanosec();
          mcap.AddMessage(s.channel, NowNs(), pub, sample.bytes.data(), sample.bytes.size());
          ++s.kept;
        }
      }
      if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    mcap.close(out);
    nlohmann::json topics = nlohmann::json::object();
    for (const Sub& s : subs) topics[s.spec->topic] = s.kept;
    report.extra()["messages"] = mcap.message_count();
    report.extra()["topics"] = topics;
    report.extra()["file"] = out;
    std::fprintf(stderr, "recorder: %llu messages -> %s\n", static_cast<unsigned long long>(mcap.message_count()), out.c_str());
    return report.finish(0, "");
  } catch (const std::exception& e) {
    return report.finish(1, e.what());
  }
}

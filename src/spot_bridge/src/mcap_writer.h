#pragma once
/// @file
/// A small MCAP writer (https://mcap.dev/spec, version 0), DDS-free, with rosbag2's conventions:
/// profile "ros2", schemas named "sensor_msgs/msg/JointState" with encoding "ros2msg" (the .msg
/// text with its dependencies, rosbag2's "=====\nMSG: pkg/Type" separators), channels with the
/// ROS topic name ("/joint_states"), message encoding "cdr" and the "offered_qos_profiles"
/// metadata, message data the CDR bytes with their 4-byte encapsulation header. Unchunked:
/// Header, Schema/Channel records, Messages, DataEnd, then a summary section (Schemas,
/// Channels, Statistics) with its SummaryOffset records, Footer, magic. CRCs are 0 ("not
/// computed", allowed by the spec). The file is written at close() through spot_io's atomic
/// writer (never a partial file).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace spot_bridge {

class McapWriter {
 public:
  explicit McapWriter(std::string library = "spot_bridge");
  /// A schema (once per name). @returns its id (>= 1).
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding, const std::string& data);
  /// A channel on a schema. @returns its id.
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                           const std::map<std::string, std::string>& metadata = {});
  /// One message; times in ns since the epoch.
  void AddMessage(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                  const std::uint8_t* data, std::size_t size);
  /// The whole file's bytes (data section, summary, footer) as close() writes them.
  [[nodiscard]] std::string finish();
  /// finish() into path, atomically (spot_io). @throws spot_io::IoError.
  void close(const std::string& path);
  [[nodiscard]] std::uint64_t message_count() const { return message_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  std::string data_;  // the data section after the header
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> counts_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::uint64_t message_count_ = 0, start_ = 0, end_ = 0;
  std::string library_;
  bool finished_ = false;
};

/// rosbag2's schema text of a ROS 2 message ("sensor_msgs/msg/JointState"): its .msg, then each
/// dependency (depth first, once) as "\n" + 80 '=' + "\nMSG: pkg/Type\n" + its .msg.
/// @throws std::invalid_argument if the type or a dependency is not one spot_bridge knows.
std::string Ros2MsgSchema(const std::string& type);

/// rosbag2's offered_qos_profiles metadata (YAML) of a reliable topic; latched: transient local.
std::string OfferedQosYaml(bool latched, int depth);

}  // namespace spot_bridge

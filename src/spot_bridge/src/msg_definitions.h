#pragma once
/// @file
/// The ROS 2 .msg definitions of every message type spot_bridge speaks, embedded at build time
/// from msg/<package>/<Type>.msg (for MCAP schemas, encoding "ros2msg").

#include <string>
#include <vector>

namespace spot_bridge {

struct MsgDefinition {
  std::string name;  ///< "sensor_msgs/msg/JointState"
  std::string text;  ///< the .msg file as written
};
const std::vector<MsgDefinition>& MsgDefinitions();

}  // namespace spot_bridge

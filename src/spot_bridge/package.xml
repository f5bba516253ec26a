<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_bridge</name>
  <version>0.1.0</version>
  <description>The stack as Fast DDS processes that speak ROS 2 on the wire (topics rt/..., ROS 2 type names, CDR): ROS 2 message types generated at build time (rosidl translate + fastddsgen -typeros2), the terrain, planner, trajectory, controller and robot nodes, --lockstep and --realtime time, the spot_launch launcher (JSON launch descriptions) and an MCAP recorder in rosbag2's conventions.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <build_depend>fastddsgen</build_depend>
  <build_depend>rosidl-tools</build_depend>
  <depend>spot_io</depend>
  <depend>terrain_io</depend>
  <depend>footstep_planner</depend>
  <depend>spot_kinematics</depend>
  <depend>spot_control</depend>
  <depend>spot_sim</depend>
  <depend>spot_pipeline</depend>
  <depend>spot_view</depend>
  <depend>libfastrtps-dev</depend>
  <depend>libfastcdr-dev</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

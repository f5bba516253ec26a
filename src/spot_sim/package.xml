<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_sim</name>
  <version>0.1.0</version>
  <description>Bullet (double precision) simulation of Spot walking on stepping stones the robot only: btMultiBody built from the URDF (urdfdom), stone prisms over a pit, a joint servo (position, velocity, feed-forward torque, per-joint gains, torque limits, latency), sensors (encoders, IMU with noise and bias, foot contact switches), perturbations (payload, pushes); the closed-loop runner with spot_control's tracker, ground-truth metrics, CSV log and summary JSON; the spot_sim CLI.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>spot_kinematics</depend>
  <depend>spot_control</depend>
  <depend>terrain_io</depend>
  <depend>spot_view</depend>
  <depend>spot_io</depend>
  <!-- only bench/spot_sim_fields (plans the benchmark fields); the library does not link it -->
  <depend>eigen</depend>
  <build_depend>libbullet-dev</build_depend>
  <build_depend>liburdfdom-dev</build_depend>
  <build_depend>liburdfdom-headers-dev</build_depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

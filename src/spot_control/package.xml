<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_control</name>
  <version>0.1.0</version>
  <description>The controller of Spot, apart from the robot (no Bullet): the robot interface types (joint commands with per-joint gains, sensor data without ground truth), the reference trajectory (joint trajectory, the reference from a crawl gait), posture feedback, feed-forward torques, the base state estimator (IMU + leg kinematics + contacts, linear Kalman filter) and the joint-level tracker.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <build_depend>spot_io</build_depend>
  <depend>spot_kinematics</depend>
  <depend>eigen</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

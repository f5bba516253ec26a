<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_kinematics</name>
  <version>0.1.0</version>
  <description>Boston Dynamics Spot model (URDF), forward kinematics, Jacobians, CoM, centroidal momentum, analytic leg IK and the crawl gait built from a front-foot pair plan.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>spot_io</depend>
  <depend>terrain_io</depend>
  <depend>eigen</depend>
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

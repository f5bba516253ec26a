<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_wbc</name>
  <version>0.1.0</version>
  <description>Whole-body centroidal trajectory optimization per footstep (paper sec. IV-C) with hard ends and the CoM kept over the shrunk support polygon, solved by Ipopt (MUMPS) with exact AutoDiff derivatives; spot_wbc CLI writing the knot and 1 kHz trajectory.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>spot_io</depend>
  <depend>spot_kinematics</depend>
  <depend>eigen</depend>
  <build_depend>coinor-libipopt-dev</build_depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>benchmark</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

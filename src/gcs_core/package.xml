<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>gcs_core</name>
  <version>0.1.0</version>
  <description>Shortest paths in graphs of convex sets: convex relaxation, randomized rounding, convex restriction, exact MICP.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>eigen</depend>
  <build_depend>coinor-libclp-dev</build_depend>
  <build_depend>coinor-libcbc-dev</build_depend>
  <build_depend>coinor-libipopt-dev</build_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

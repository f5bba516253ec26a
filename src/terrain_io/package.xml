<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>terrain_io</name>
  <version>0.1.0</version>
  <description>Stepping-stone terrains for the Spot footstep planner: convex stones (V- and H-representation), validated JSON terrain files, seeded terrain generators, stepping stones from OctoMap height maps, and the terrain_gen, octomap_to_terrain and terrain_to_octomap CLIs.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>spot_io</depend>
  <depend>eigen</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>libcli11-dev</build_depend>
  <depend>liboctomap-dev</depend>
  <build_depend>libboost-dev</build_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

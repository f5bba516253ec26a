<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_pipeline</name>
  <version>0.1.0</version>
  <description>The whole spot-gcs pipeline in one process: terrain, GCS footstep plan, crawl gait, whole-body trajectory (spot_wbc) or the gait reference, Bullet simulation; the spot_pipeline CLI and the spot_wbc to spot_sim trajectory conversion.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>terrain_io</depend>
  <depend>footstep_planner</depend>
  <depend>spot_kinematics</depend>
  <depend>spot_wbc</depend>
  <depend>spot_control</depend>
  <depend>spot_sim</depend>
  <depend>spot_view</depend>
  <depend>spot_io</depend>
  <depend>eigen</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>libcli11-dev</build_depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_view</name>
  <version>0.1.0</version>
  <description>The self-contained 3-D replay of a run (replay.html): three.js + urdf-loader bundled by esbuild at build time, the run's log, URDF, terrain and plan inlined; the spot_view CLI; browser tests in headless Chromium (playwright-core).</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>spot_io</depend>
  <depend>terrain_io</depend>
  <depend>spot_kinematics</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <build_depend>libcli11-dev</build_depend>
  <depend>zlib</depend>
  <build_depend>nodejs</build_depend>
  <build_depend>npm</build_depend>
  <test_depend>gtest</test_depend>
  <test_depend>chromium</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

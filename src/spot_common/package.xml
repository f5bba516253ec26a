<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_common</name>
  <version>0.1.0</version>
  <description>Shared CMake settings for the spot-gcs workspace: C++17, warnings, sanitizers, install/export helpers.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

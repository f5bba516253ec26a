<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>spot_io</name>
  <version>0.1.0</version>
  <description>The workspace's one file writer and reader: atomic writes (temporary file in the target folder, checked writes, fsync, rename), output checks before the work starts, size-limited reads, JSON parsing with file/line/column errors, XML escaping for SVG output.</description>
  <maintainer email="dev@spot-gcs.local">spot-gcs developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>cmake</buildtool_depend>
  <build_depend>spot_common</build_depend>
  <depend>nlohmann-json3-dev</depend>
  <test_depend>gtest</test_depend>
  <export>
    <build_type>cmake</build_type>
  </export>
</package>

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- A team's package in the same colcon workspace as fsd (tests/colcon/run.sh). -->
<package format="3">
  <name>fsd_colcon_consumer</name>
  <version>0.1.0</version>
  <description>Builds against the fsd package of its colcon workspace.</description>
  <maintainer email="fsd-maintainers@example.org">the fsd authors</maintainer>
  <license>MIT</license>

  <buildtool_depend>cmake</buildtool_depend>
  <depend>fsd</depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- colcon / ROS 2 manifest: put this repository in a workspace's src/ and other
     packages can find_package(fsd). The version must equal project(fsd VERSION ...) in
     CMakeLists.txt (tests/colcon/run.sh checks it). Dependencies are rosdep keys. -->
<package format="3">
  <name>fsd</name>
  <version>0.1.0</version>
  <description>
    Formula Student Driverless autonomous stack as a CMake package: vehicle models, state
    estimation (EKF), cone perception, FastSLAM, centerline search, MPC, EBS supervision,
    CAN, a closed-loop simulator and thin apps.
  </description>
  <maintainer email="fsd-maintainers@example.org">the fsd authors</maintainer>
  <license>MIT</license>
  <author>the fsd authors</author>

  <buildtool_depend>cmake</buildtool_depend>

  <!-- Libraries: needed to build fsd and by every package that links it. -->
  <build_depend>eigen</build_depend>
  <build_export_depend>eigen</build_export_depend>
  <depend>yaml-cpp</depend>
  <depend>libceres-dev</depend>
  <depend>libnlopt-cxx-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>nlohmann-json-dev</depend>
  <!-- The apps' command lines (header only). -->
  <build_depend>libcli11-dev</build_depend>

  <!-- Only with -DFSD_BUILD_TESTS=ON / -DFSD_BUILD_BENCHMARKS=ON. -->
  <test_depend>gtest</test_depend>
  <test_depend>gmock</test_depend>
  <test_depend>benchmark</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>

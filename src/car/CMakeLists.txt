# SPDX-License-Identifier: MIT
# The car: CAN I/O over the car's DBC, the loop that steps the stack, the cameras'
# perception (on the loop's thread or a worker's), cone-frame logs and recordings, and
# fsd-car's configuration (YAML -> FsdCarConfig; its schema builder and loader are also
# what the simulator's configuration file is read with).
find_package(Threads REQUIRED)
find_package(yaml-cpp 0.7 REQUIRED)
fsd_add_module(car
  SOURCES can_io.cpp car_loop.cpp cameras.cpp perception_worker.cpp config.cpp
  DEPS fsd::can fsd::mission fsd::ebs fsd::vision fsd::perception yaml-cpp Threads::Threads
  PRIVATE_DEPS fsd::io
  FIND_DEPENDENCIES "Threads" "yaml-cpp")
# GCC 12 at -O3 reports a false -Wrestrict on `"text" + std::string` (GCC bug 105329),
# which the configuration's key paths and messages use throughout (as in src/can).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  set_source_files_properties(config.cpp PROPERTIES COMPILE_OPTIONS "-Wno-restrict")
endif()

# SPDX-License-Identifier: MIT
# Track YAML is read with libyaml's event parser (fast, memory proportional to the file).
find_package(LibYAML REQUIRED)

# Compile the PacSim layouts into the library so apps work without data files.
set(_tracks ${PROJECT_SOURCE_DIR}/data/tracks/pacsim)
file(READ ${_tracks}/FSG19.yaml FSD_TRACK_FSG19)
file(READ ${_tracks}/acceleration.yaml FSD_TRACK_ACCELERATION)
file(READ ${_tracks}/skidpad.yaml FSD_TRACK_SKIDPAD)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${_tracks}/FSG19.yaml ${_tracks}/acceleration.yaml ${_tracks}/skidpad.yaml)
configure_file(builtin_tracks.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_tracks.cpp @ONLY)

fsd_add_module(io
  SOURCES track_io.cpp track_format.cpp track_writer.cpp csv_readers.cpp yaml_readers.cpp yaml_tree.cpp
          parse_error.cpp data_files.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/builtin_tracks.cpp
  DEPS fsd::core
  PRIVATE_DEPS LibYAML::LibYAML
  FIND_DEPENDENCIES "LibYAML")
target_include_directories(fsd_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The last place data_file() looks: the data folder of the prefix this build installs to.
set_source_files_properties(data_files.cpp PROPERTIES COMPILE_DEFINITIONS
                            FSD_INSTALL_DATA_DIR="${CMAKE_INSTALL_PREFIX}/${FSD_INSTALL_DATA_DIR}")

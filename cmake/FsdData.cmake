# SPDX-License-Identifier: MIT
# The data the apps use at run time (the car's DBC, the cone model, the track files) and
# the shipped configuration: installed to <prefix>/share/fsd/{data,config} and copied to
# the same place in the build tree, <build>/share/fsd/..., so a program finds them next
# to itself in both (fsd/io/data_files.hpp) and never reads the source tree.
include_guard(GLOBAL)

set(FSD_DATA_FILES
    can/fsd.dbc
    models/cone_centernet.onnx models/cone_centernet.md
    tracks/NOTICE
    tracks/pacsim/FSG19.yaml tracks/pacsim/acceleration.yaml tracks/pacsim/skidpad.yaml
    tracks/fssim/acceleration.yaml tracks/fssim/skidpad.yaml
    tracks/eufs_sim/comp_2021.csv
    tracks/track_database/fsds_competition_1_cones.csv
    tracks/track_database/fsds_competition_1_center_line.csv)
set(FSD_CONFIG_FILES fsd-car.yaml sim/default.yaml sim/harsh.yaml)

set(FSD_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/fsd/data)
set(FSD_BUILD_SHARE_DIR ${PROJECT_BINARY_DIR}/share/fsd)

function(_fsd_ship_files source_root build_root install_root)
  foreach(f IN LISTS ARGN)
    get_filename_component(sub ${f} DIRECTORY)
    configure_file(${source_root}/${f} ${build_root}/${f} COPYONLY)
    install(FILES ${source_root}/${f} DESTINATION ${install_root}/${sub})
  endforeach()
endfunction()
_fsd_ship_files(${PROJECT_SOURCE_DIR}/data ${FSD_BUILD_SHARE_DIR}/data ${FSD_INSTALL_DATA_DIR} ${FSD_DATA_FILES})
_fsd_ship_files(${PROJECT_SOURCE_DIR}/config ${FSD_BUILD_SHARE_DIR}/config ${CMAKE_INSTALL_DATADIR}/fsd/config
                ${FSD_CONFIG_FILES})

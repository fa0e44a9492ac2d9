# SPDX-License-Identifier: MIT
# End-to-end tests of the command-line apps (exit codes, outputs, determinism).
# Every app: --help / -h, --version and a usage error as the README's conventions say.
foreach(_app fsd-sim fsd-track fsd-ebs fsd-can fsd-car fsd-dataset fsd-campaign)
  if(TARGET ${_app})
    string(REPLACE "-" "_" _name ${_app})
    set(_before "")
    if(_app STREQUAL "fsd-campaign")
      set(_before "-DBOGUS_BEFORE=report|${CMAKE_CURRENT_BINARY_DIR}")
    endif()
    add_test(NAME app.${_name}_conventions COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${_app}> -DAPP=${_app}
             -DVERSION=${PROJECT_VERSION} ${_before} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_conventions.cmake)
  endif()
endforeach()
if(TARGET fsd-track)
  add_test(NAME app.fsd_track COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-track>
           -DDATA=${PROJECT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_track
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_track_cli.cmake)
endif()
if(TARGET fsd-track)
  # The apps' JSON escaping, read back with nlohmann-json.
  find_package(nlohmann_json 3 CONFIG REQUIRED)
  add_executable(fsd_app_json_test json_escaping_test.cpp)
  target_link_libraries(fsd_app_json_test PRIVATE fsd_test_support nlohmann_json::nlohmann_json GTest::gtest
                                                  GTest::gtest_main)
  target_compile_definitions(fsd_app_json_test PRIVATE FSD_TRACK_EXE="$<TARGET_FILE:fsd-track>")
  add_dependencies(fsd_app_json_test fsd-track)
  fsd_warnings(fsd_app_json_test PRIVATE)
  gtest_discover_tests(fsd_app_json_test DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
if(TARGET fsd-sim AND TARGET fsd-ebs AND TARGET fsd-track)
  # Output paths checked before the work, no "wrote" for a file that was not written.
  set(_dataset "")
  if(TARGET fsd-dataset)
    set(_dataset -DDATASET=$<TARGET_FILE:fsd-dataset> -DMODEL=${PROJECT_SOURCE_DIR}/data/models/cone_centernet.onnx)
  endif()
  add_test(NAME app.cli_outputs COMMAND ${CMAKE_COMMAND} -DEBS=$<TARGET_FILE:fsd-ebs> -DSIM=$<TARGET_FILE:fsd-sim>
           -DTRACK=$<TARGET_FILE:fsd-track> ${_dataset} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_outputs
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_outputs.cmake)
endif()
if(TARGET fsd-sim)
  add_test(NAME app.fsd_sim COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-sim>
           -DDATA=${PROJECT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_sim
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_sim_cli.cmake)
  # --config / --print-config: the shipped profiles (config/sim), bad files refused.
  add_test(NAME app.fsd_sim_config COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-sim>
           -DCONFIG=${PROJECT_SOURCE_DIR}/config/sim -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_sim_config
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_sim_config_cli.cmake)
  # The stack on the car's camera pipeline with each detector (acceleration: a short run).
  add_test(NAME app.fsd_sim_camera_detectors COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-sim>
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_sim_camera_detectors
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_sim_camera_detectors.cmake)
endif()
if(TARGET fsd-sim AND TARGET fsd-track)
  # The stack's report (default driver): figures recomputed from the written files.
  add_test(NAME app.fsd_sim_report COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-sim>
           -DTRACK_EXE=$<TARGET_FILE:fsd-track> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_sim_report
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_sim_report.cmake)
endif()
if(TARGET fsd-sim AND TARGET fsd-track)
  # The minimum-time reference in summary.json and fsd-track raceline.
  add_test(NAME app.fsd_sim_reference COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-sim>
           -DTRACK_EXE=$<TARGET_FILE:fsd-track> -DDATA=${PROJECT_SOURCE_DIR}/data
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_sim_reference -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_sim_reference.cmake)
endif()
if(TARGET fsd-sim AND TARGET fsd-track)
  # Track input end to end: absurd geometry refused, plausible files read, warnings printed.
  add_test(NAME app.track_input COMMAND ${CMAKE_COMMAND} -DTRACK_EXE=$<TARGET_FILE:fsd-track>
           -DSIM_EXE=$<TARGET_FILE:fsd-sim> -DDATA=${PROJECT_SOURCE_DIR}/data -DSRC=${PROJECT_SOURCE_DIR}
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/track_input -P ${CMAKE_CURRENT_SOURCE_DIR}/track_input_cli.cmake)
endif()
if(TARGET fsd-ebs)
  add_test(NAME app.fsd_ebs COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-ebs>
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_ebs
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_ebs_cli.cmake)
endif()
if(TARGET fsd-can)
  add_test(NAME app.fsd_can COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-can>
           -DDATA=${PROJECT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_can
           -DCORPUS=${PROJECT_SOURCE_DIR}/tests/can/corpus
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_can_cli.cmake)
endif()
if(TARGET fsd_car)
  # fsd-car's configuration: a unit test of the library and the --check-config CLI.
  add_executable(fsd_car_config_test fsd_car_config_test.cpp)
  target_link_libraries(fsd_car_config_test PRIVATE fsd::car fsd_test_support GTest::gtest GTest::gtest_main)
  fsd_warnings(fsd_car_config_test PRIVATE)
  gtest_discover_tests(fsd_car_config_test DISCOVERY_MODE PRE_TEST WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
if(TARGET fsd-car)
  add_test(NAME app.fsd_car COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-car>
           -DSRC=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_car
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_car_cli.cmake)
endif()
if(TARGET fsd-car AND TARGET fsd-sim)
  # fsd-sim --driver stack --record, fsd-car --replay: the same commands.
  add_test(NAME app.fsd_car_replay COMMAND ${CMAKE_COMMAND} -DSIM=$<TARGET_FILE:fsd-sim> -DEXE=$<TARGET_FILE:fsd-car>
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_car_replay
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_car_replay.cmake)
endif()
if(TARGET fsd-dataset)
  # fsd-dataset: usage errors, render outputs, evaluate / --sweep figures with the shipped model.
  add_test(NAME app.fsd_dataset COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-dataset>
           -DMODEL=${PROJECT_SOURCE_DIR}/data/models/cone_centernet.onnx -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_dataset
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_dataset_cli.cmake)
endif()
if(TARGET fsd-campaign AND TARGET fsd-sim)
  # fsd-campaign: bad campaign files, usage, slurm --dry-run, report's exit code.
  add_test(NAME app.fsd_campaign COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-campaign> -DSIM=$<TARGET_FILE:fsd-sim>
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_campaign -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_campaign_cli.cmake)
  # A campaign killed (SIGKILL, SIGTERM) and resumed ends with the uninterrupted results.csv.
  # Under the sanitizers the cases are short acceleration runs (the same code paths).
  set(_fsd_campaign_cases "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    set(_fsd_campaign_cases short)
  endif()
  add_test(NAME app.fsd_campaign_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fsd_campaign_resume.sh
           $<TARGET_FILE:fsd-campaign> $<TARGET_FILE:fsd-sim> ${PROJECT_SOURCE_DIR}/data
           ${CMAKE_CURRENT_BINARY_DIR}/fsd_campaign_resume ${_fsd_campaign_cases})
  set_tests_properties(app.fsd_campaign_resume PROPERTIES TIMEOUT 600)
endif()

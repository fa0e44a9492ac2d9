# End-to-end tests of the command-line apps (exit codes, outputs, determinism).
if(TARGET fsd-track)
  add_test(NAME app.fsd_track COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-track>
           -DDATA=${PROJECT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_track
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_track_cli.cmake)
endif()
if(TARGET fsd-sim)
  add_test(NAME app.fsd_sim COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:fsd-sim>
           -DDATA=${PROJECT_SOURCE_DIR}/data -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fsd_sim
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fsd_sim_cli.cmake)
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

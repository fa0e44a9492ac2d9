# SPDX-License-Identifier: MIT
# The car: its CAN <-> stack mapping, cones.csv and record.yaml, its cameras (rendered
# image directories, live cameras behind a LiveFrameSource) and the perception worker.
# With the apps built, the camera tests also run fsd-car --run on what they wrote.
fsd_add_test_suite(car)
target_compile_definitions(fsd_car_tests PRIVATE FSD_CAR_CAMERA_WORK="${CMAKE_CURRENT_BINARY_DIR}/work")
if(FSD_BUILD_APPS)
  target_compile_definitions(fsd_car_tests PRIVATE FSD_CAR_EXE="$<TARGET_FILE:fsd-car>")
  add_dependencies(fsd_car_tests fsd-car)
endif()

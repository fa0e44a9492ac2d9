add_executable(fsd-sim main.cpp report.cpp time_plot.cpp)
# The simulator wires every module of the stack: the EKF, FastSLAM, the MPC (--driver mpc)
# and camera perception on rendered images (--perception camera).
target_link_libraries(fsd-sim PRIVATE fsd::sim fsd::estimation fsd::slam fsd::control fsd::vision fsd::io
                                      fsd_app_common)
# --record DIR: the stack through the car's CAN mapping (apps/common/car_can_io.hpp); with
# --perception camera through the car's camera pipeline too (apps/common/car_camera.hpp).
target_link_libraries(fsd-sim PRIVATE fsd_car_io fsd_car_camera)
fsd_warnings(fsd-sim PRIVATE)
# The end-to-end tests (tests/apps) run several closed-loop simulations with the EKF and
# FastSLAM; the simulation loop is compiled optimised even in Debug builds to keep them fast.
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-O2")
install(TARGETS fsd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(fsd-sim PRIVATE FSD_DEFAULT_CONE_MODEL="${PROJECT_SOURCE_DIR}/data/models/cone_centernet.onnx")

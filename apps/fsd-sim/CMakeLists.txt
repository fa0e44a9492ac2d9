# SPDX-License-Identifier: MIT
add_executable(fsd-sim main.cpp report.cpp time_plot.cpp summary_blocks.cpp race_reference.cpp lap_plots.cpp)
# The simulator wires every module of the stack through fsd::closed_loop: the EKF, FastSLAM,
# the MPC (--driver mpc), camera perception on rendered images (--perception camera) and
# the car's CAN loop (--record DIR).
target_link_libraries(fsd-sim PRIVATE fsd::closed_loop fsd::io fsd::plot fsd_app_common)
fsd_warnings(fsd-sim PRIVATE)
# The end-to-end tests (tests/apps) run several closed-loop simulations with the EKF and
# FastSLAM; the simulation loop is compiled optimised even in Debug builds to keep them fast.
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-O2")
install(TARGETS fsd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# SPDX-License-Identifier: MIT
# The simulator joined with the stack (fsd::sim and fsd::mission never include each other):
# simulated sensors -> EKF samples and SLAM frames, the stack, EKF, SLAM and MPC drivers,
# camera perception on rendered images, the stack driven through the car's CAN loop, and
# the simulator's configuration file (sim_config.cpp, read with fsd-car's schema rules).
fsd_add_module(closed_loop SOURCES sim_config.cpp DEPS fsd::sim fsd::mission fsd::car fsd::vision)

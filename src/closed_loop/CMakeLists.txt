# The simulator joined with the stack (fsd::sim and fsd::mission never include each other):
# simulated sensors -> EKF samples and SLAM frames, the stack, EKF, SLAM and MPC drivers,
# camera perception on rendered images, and the stack driven through the car's CAN loop.
fsd_add_module(closed_loop HEADER_ONLY DEPS fsd::sim fsd::mission fsd::car fsd::vision)

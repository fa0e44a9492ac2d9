# Ceres is used only for ceres::Jet (the spline is differentiated by the MPC).
find_package(Ceres REQUIRED)
fsd_add_test_suite(planning LIBS Ceres::ceres)

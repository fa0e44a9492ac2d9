# SPDX-License-Identifier: MIT
add_executable(fsd-track main.cpp)
target_link_libraries(fsd-track PRIVATE fsd::io fsd::sim fsd::planning fsd::plot fsd_app_common)
fsd_warnings(fsd-track PRIVATE)
install(TARGETS fsd-track RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# SPDX-License-Identifier: MIT
add_executable(fsd-can main.cpp)
target_link_libraries(fsd-can PRIVATE fsd::can fsd_app_common)
fsd_warnings(fsd-can PRIVATE)
install(TARGETS fsd-can RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

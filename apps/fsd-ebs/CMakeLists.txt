# SPDX-License-Identifier: MIT
add_executable(fsd-ebs main.cpp)
target_link_libraries(fsd-ebs PRIVATE fsd::ebs fsd::plot fsd_app_common)
fsd_warnings(fsd-ebs PRIVATE)
install(TARGETS fsd-ebs RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

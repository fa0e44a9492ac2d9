add_executable(fsd-sim main.cpp report.cpp)
target_link_libraries(fsd-sim PRIVATE fsd::sim fsd::estimation fsd::io fsd_app_common)
fsd_warnings(fsd-sim PRIVATE)
install(TARGETS fsd-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# fsd-car: the stack on the car: its configuration library (YAML -> FsdCarConfig),
# --check-config, --run (CAN bus or log), --replay (a fsd-sim --record directory) and
# --compare-commands.
# The configuration covers every module, so it needs them all (a build that skips one
# skips fsd-car).
foreach(_m models estimation slam planning control ebs mission can perception vision car)
  if(NOT TARGET fsd_${_m})
    message(STATUS "fsd-car: skipped (module ${_m} not built)")
    return()
  endif()
endforeach()
find_package(yaml-cpp 0.7 REQUIRED)
add_library(fsd_car_config STATIC config.cpp)
target_include_directories(fsd_car_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsd_car_config PUBLIC fsd::models fsd::estimation fsd::slam fsd::planning fsd::control
                      fsd::ebs fsd::mission fsd::can fsd::perception fsd::vision yaml-cpp)
fsd_warnings(fsd_car_config PRIVATE)
# GCC 12 at -O3 reports a false -Wrestrict on `"text" + std::string` (GCC bug 105329),
# which the key paths and messages use throughout (as in src/can).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fsd_car_config PRIVATE -Wno-restrict)
endif()

add_executable(fsd-car main.cpp)
target_link_libraries(fsd-car PRIVATE fsd_car_config fsd::car fsd_app_common)
fsd_warnings(fsd-car PRIVATE)
install(TARGETS fsd-car RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

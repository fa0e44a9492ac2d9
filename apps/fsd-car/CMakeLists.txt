# SPDX-License-Identifier: MIT
# fsd-car: the stack on the car: --check-config, --run (CAN bus or log), --replay (a
# fsd-sim --record directory) and --compare-commands. Its configuration (YAML ->
# FsdCarConfig, fsd/car/config.hpp) is part of fsd::car and covers every module, so it
# needs them all (a build that skips one skips fsd-car).
foreach(_m models estimation slam planning control ebs mission can perception vision car)
  if(NOT TARGET fsd_${_m})
    message(STATUS "fsd-car: skipped (module ${_m} not built)")
    return()
  endif()
endforeach()
add_executable(fsd-car main.cpp)
target_link_libraries(fsd-car PRIVATE fsd::car fsd_app_common)
fsd_warnings(fsd-car PRIVATE)
install(TARGETS fsd-car RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

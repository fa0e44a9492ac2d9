# SPDX-License-Identifier: MIT
# libFuzzer targets (the `fuzz` preset: clang, every library built with ASan + UBSan and
# fuzzer coverage). One harness per untrusted input: track files, the simulator's set-up
# from a track, DBC files, candump logs, fsd-car's configuration. scripts/fuzz.sh builds
# and runs them over their seed corpora (tests/fuzz/corpus/<target>/).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FSD_BUILD_FUZZERS needs clang (-fsanitize=fuzzer): use the fuzz preset")
endif()

add_custom_target(fsd_fuzzers)
function(fsd_fuzzer name)
  add_executable(fsd_fuzz_${name} ${name}_fuzz.cpp)
  target_link_libraries(fsd_fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fsd_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  fsd_warnings(fsd_fuzz_${name} PRIVATE)
  add_dependencies(fsd_fuzzers fsd_fuzz_${name})
endfunction()

fsd_fuzzer(track fsd::io)
fsd_fuzzer(scenario fsd::io fsd::sim)
fsd_fuzzer(dbc fsd::can)
fsd_fuzzer(candump fsd::can)
fsd_fuzzer(car_config fsd::car)

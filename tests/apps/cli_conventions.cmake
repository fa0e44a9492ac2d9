# SPDX-License-Identifier: MIT
# One app's command-line convention (docs/architecture.md, "Command-line conventions"):
#   --help and -h: the usage on stdout, nothing on stderr, exit 0;
#   --version: exactly "<app> <the CMake project version>", exit 0;
#   an unknown flag: exit 2, a message naming it on stderr, nothing on stdout.
# -DEXE=<the app> -DAPP=<its name> -DVERSION=${PROJECT_VERSION}
# [-DBOGUS_BEFORE=a|b]: arguments before the unknown flag ("|"-separated), for an app
# that reports a missing subcommand before an unknown flag (CLI11).
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

foreach(flag --help -h)
  run(0 o e ${flag})
  string(TOLOWER "${o}" lower)
  expect_contains("${lower}" "usage")
  expect_contains("${o}" "${APP}")
  if(NOT e STREQUAL "")
    message(FATAL_ERROR "${APP} ${flag}: the usage belongs on stdout, stderr has:\n${e}")
  endif()
endforeach()

run(0 o e --version)
if(NOT o STREQUAL "${APP} ${VERSION}\n")
  message(FATAL_ERROR "${APP} --version printed '${o}', expected '${APP} ${VERSION}'")
endif()

string(REPLACE "|" ";" before "${BOGUS_BEFORE}")
run(2 o e ${before} --no-such-flag)
expect_contains("${e}" "--no-such-flag")
if(NOT o STREQUAL "")
  message(FATAL_ERROR "${APP} --no-such-flag: a usage error prints on stderr only, stdout has:\n${o}")
endif()

# SPDX-License-Identifier: MIT
# fsd-sim --config and --print-config: the shipped profiles, the profile in summary.json,
# printing then reading back, and a bad file refused (exit 2, key and line, nothing written).
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# --print-config without --config is the built-in configuration: config/sim/default.yaml.
run(0 o e --print-config)
file(READ ${CONFIG}/default.yaml shipped_default)
if(NOT o STREQUAL shipped_default)
  message(FATAL_ERROR "--print-config differs from config/sim/default.yaml (regenerate it with fsd-sim --print-config)")
endif()

# The harsh profile: a short run, and summary.json names it.
run(0 o e --config ${CONFIG}/harsh.yaml --laps 1 --out ${WORK}/harsh --quiet)
file(READ ${WORK}/harsh/summary.json s)
expect_contains("${s}" "\"config\":{\"path\":\"${CONFIG}/harsh.yaml\",\"hash\":\"")
string(REGEX MATCH "\"hash\":\"([0-9a-f]+)\"" _ "${s}")
set(harsh_hash "${CMAKE_MATCH_1}")

# Its effective configuration printed and read back: the same configuration (same hash).
run(0 harsh_yaml e --config ${CONFIG}/harsh.yaml --print-config)
expect_contains("${harsh_yaml}" "  false_positive_mean_per_frame: 1.5\n")
file(WRITE ${WORK}/printed.yaml "${harsh_yaml}")
run(0 o e --config ${WORK}/printed.yaml --print-config)
if(NOT o STREQUAL harsh_yaml)
  message(FATAL_ERROR "printing the read-back configuration differs")
endif()
run(0 o e --config ${WORK}/printed.yaml --laps 1 --out ${WORK}/printed --quiet)
file(READ ${WORK}/printed/summary.json s)
expect_contains("${s}" "\"hash\":\"${harsh_hash}\"")

# The built-in run records its profile too.
run(0 o e --laps 1 --out ${WORK}/builtin --quiet)
file(READ ${WORK}/builtin/summary.json s)
expect_contains("${s}" "\"config\":{\"path\":\"built-in\",\"hash\":\"")

# An unknown key: exit 2 naming the key and its line, nothing written.
file(WRITE ${WORK}/unknown.yaml "detector:\n  near_camera:\n    miss_probabilty: 0.2\n")
run(2 o e --config ${WORK}/unknown.yaml --out ${WORK}/bad1)
expect_contains("${e}" "unknown.yaml:3:5: detector.near_camera.miss_probabilty: unknown key")
# A value out of range and one of the wrong type: the same.
file(WRITE ${WORK}/range.yaml "sensors:\n  gnss:\n    schedule:\n      rate_hz: 0.0\n")
run(2 o e --config ${WORK}/range.yaml --out ${WORK}/bad2)
expect_contains("${e}" "range.yaml:4:7: sensors.gnss.schedule.rate_hz: schedule.rate_hz must be finite and > 0")
file(WRITE ${WORK}/type.yaml "stack:\n  control:\n    horizon: long\n")
run(2 o e --config ${WORK}/type.yaml --print-config)
expect_contains("${e}" "type.yaml:3:14: stack.control.horizon: expected an integer")
run(2 o e --config ${WORK}/missing.yaml --out ${WORK}/bad3)
expect_contains("${e}" "missing.yaml: cannot open the configuration file")
foreach(d bad1 bad2 bad3)
  if(EXISTS ${WORK}/${d})
    message(FATAL_ERROR "a bad configuration still wrote ${d}")
  endif()
endforeach()

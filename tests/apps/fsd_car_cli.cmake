# SPDX-License-Identifier: MIT
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# The shipped configuration checks out (its DBC is found relative to config/).
run(0 o e --check-config ${SRC}/config/fsd-car.yaml)
expect_contains("${o}" "fsd-car.yaml: ok")
expect_contains("${o}" "mission: trackdrive (10 laps)")
expect_contains("${o}" "cameras: 2")
expect_contains("${o}" "dbc: 14 messages")

# --print-default-config is the shipped file and loads back.
run(0 o e --print-default-config)
file(WRITE ${WORK}/config/generated.yaml "${o}")
file(READ ${SRC}/config/fsd-car.yaml shipped)
if(NOT o STREQUAL shipped)
  message(FATAL_ERROR "config/fsd-car.yaml differs from fsd-car --print-default-config")
endif()

# Errors: file:line:column, the key path, exit 2.
file(WRITE ${WORK}/bad_type.yaml "can:\n  dbc: ${SRC}/data/can/fsd.dbc\ncontrol:\n  horizon: abc\n")
run(2 o e --check-config ${WORK}/bad_type.yaml)
expect_contains("${e}" "bad_type.yaml:4:12: control.horizon: expected an integer, got 'abc'")
file(WRITE ${WORK}/unknown.yaml "slam:\n  partcles: 100\n")
run(2 o e --check-config ${WORK}/unknown.yaml)
expect_contains("${e}" "unknown.yaml:2:3: slam.partcles: unknown key (did you mean 'particles'?)")
file(WRITE ${WORK}/invalid.yaml "mission:\n  kind: skidpad\n  laps: 2\n")
run(2 o e --check-config ${WORK}/invalid.yaml)
expect_contains("${e}" "invalid.yaml:3:3: mission.laps: MissionSpec: skidpad drives exactly 4 laps")
# A configuration whose DBC does not exist.
file(WRITE ${WORK}/nodbc.yaml "can: {dbc: missing.dbc}\n")
run(2 o e --check-config ${WORK}/nodbc.yaml)
expect_contains("${e}" "can.dbc")
# A vendor DBC with overlapping signals: refused by default, loaded with a warning when
# the configuration asks for lenient reading.
file(WRITE ${WORK}/vendor.dbc "BU_: A\nBO_ 100 M: 8 A\n SG_ S : 0|8@1+ (1,0) [0|0] \"\" A\n SG_ T : 4|8@1+ (1,0) [0|0] \"\" A\n")
file(WRITE ${WORK}/vendor_strict.yaml "can: {dbc: vendor.dbc}\n")
run(2 o e --check-config ${WORK}/vendor_strict.yaml)
expect_contains("${e}" "vendor.dbc:4:6: signal 'T' overlaps signal 'S' in M")
file(WRITE ${WORK}/vendor_lenient.yaml "can: {dbc: vendor.dbc, dbc_options: {lenient: true}}\n")
run(0 o e --check-config ${WORK}/vendor_lenient.yaml)
expect_contains("${e}" "vendor.dbc:4:6: warning: signal 'T' overlaps signal 'S' in M")
expect_contains("${o}" "dbc: 1 messages")
run(2 o e --check-config ${WORK}/does-not-exist.yaml)
expect_contains("${e}" "cannot open the configuration file")
# Usage errors.
run(2 o e)
expect_contains("${e}" "fsd-car: missing command")
run(2 o e --check-config)
expect_contains("${e}" "fsd-car: --check-config needs a value")
run(2 o e --check-config a.yaml --print-default-config)
expect_contains("${e}" "--check-config excludes --print-default-config")
run(2 o e --frobnicate)
expect_contains("${e}" "'--frobnicate'")
run(2 o e --run ${WORK}/vendor_lenient.yaml --duration)
expect_contains("${e}" "fsd-car: --duration needs a value")
run(2 o e --run ${WORK}/vendor_lenient.yaml --duration abc)
expect_contains("${e}" "fsd-car: --duration must be a positive number of seconds")

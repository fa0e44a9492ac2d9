# SPDX-License-Identifier: MIT
# Track input end to end (issues 35 and 41): fsd-track and fsd-sim on files that
# crashed or ran away (exit 2 with file, line or element and rule), on plausible
# files they refused (BOM, comments, reordered columns, shuffled lists), and the
# warnings they print for what a reader assumed.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(EUFS_HEADER "tag,x,y,direction,x_variance,y_variance,xy_covariance\n")

# FSG19 with every blue cone at one point and every yellow cone at another
# (segfault before), and a blue ring with all yellow cones at one point (SIGFPE).
file(READ ${DATA}/tracks/pacsim/FSG19.yaml fsg)
string(REGEX REPLACE "position: [^\n]*\n    class: blue" "position: [5.0, 5.0, 0.0]\n    class: blue" points "${fsg}")
string(REGEX REPLACE "position: [^\n]*\n    class: yellow" "position: [10.0, -3.0, 0.0]\n    class: yellow" points "${points}")
file(WRITE ${WORK}/points.yaml "${points}")
string(REGEX REPLACE "position: [^\n]*\n    class: yellow" "position: [10.0, -3.0, 0.0]\n    class: yellow" ring_point "${fsg}")
file(WRITE ${WORK}/ring_point.yaml "${ring_point}")
set(eufs_points "${EUFS_HEADER}")
foreach(i RANGE 40)
  string(APPEND eufs_points "blue,5,5,0,0,0,0\nyellow,10,-3,0,0,0,0\n")
endforeach()
file(WRITE ${WORK}/points.csv "${eufs_points}")
# One coordinate typed as 1682000000 (bad_alloc before) and one as 1e308 (unbounded memory).
string(REPLACE "[8.255313378836474," "[1682000000," big "${fsg}")
file(WRITE ${WORK}/big.yaml "${big}")
string(REPLACE "[8.255313378836474," "[1e308," huge "${fsg}")
file(WRITE ${WORK}/huge.yaml "${huge}")

set(EXE ${SIM_EXE})
foreach(mission trackdrive acceleration)
  run(2 o e --track ${WORK}/points.yaml --mission ${mission} --driver oracle --quiet --out ${WORK}/sim)
  expect_contains("${e}" "fsd-sim: track 'points': distinct_points: left (blue) boundary has 1 distinct point (82 cones within 0.1 m of (5.00, 5.00))")
  run(2 o e --track ${WORK}/big.yaml --mission ${mission} --quiet --out ${WORK}/sim)
  expect_contains("${e}" "big.yaml:17: extent: left.position x = 1682000000 m is outside +-10000 m")
  run(2 o e --track ${WORK}/huge.yaml --mission ${mission} --quiet --out ${WORK}/sim)
  expect_contains("${e}" "huge.yaml:17: extent: left.position x = 1e+308 m")
endforeach()
run(2 o e --track ${WORK}/ring_point.yaml --driver oracle --quiet --out ${WORK}/sim)
expect_contains("${e}" "distinct_points: right (yellow) boundary has 1 distinct point")
run(2 o e --track ${WORK}/points.csv --mission acceleration --driver oracle --quiet --out ${WORK}/sim)  # inferred open
expect_contains("${e}" "distinct_points: left (blue) boundary has 1 distinct point (41 cones")

set(EXE ${TRACK_EXE})
run(2 o e info ${WORK}/big.yaml)
expect_contains("${e}" "big.yaml:17: extent: left.position x = 1682000000 m")
run(0 o e info ${WORK}/points.yaml --json)
expect_contains("${e}" "fsd-track: warning: ${WORK}/points.yaml: 153 cones are listed twice")

# Plausible files that were "not a track file": BOM, comment lines, reordered columns
# with spaces, YAML True; a commented EPFL centerline header.
string(REPLACE "lanesFirstWithLastConnected: true" "lanesFirstWithLastConnected: True" fsg_true "${fsg}")
string(ASCII 239 187 191 bom)  # the UTF-8 byte order mark
file(WRITE ${WORK}/bom.yaml "${bom}# FSG 2019\n${fsg_true}")
run(0 o e info ${WORK}/bom.yaml --json)
expect_contains("${o}" "\"blue\":82,\"yellow\":73")
expect_contains("${o}" "\"closed\":true")
file(WRITE ${WORK}/columns.csv "# exported\nx, y, tag, direction, x_variance, y_variance, xy_covariance\n0, 5, car_start, 0, 0, 0, 0\n1, 2, blue, 0, 0, 0, 0\n1, -2, yellow, 0, 0, 0, 0\n")
run(0 o e info ${WORK}/columns.csv --json)
expect_contains("${o}" "\"blue\":1,\"yellow\":1")
file(READ ${DATA}/tracks/track_database/fsds_competition_1_center_line.csv cl)
file(WRITE ${WORK}/epfl_center_line.csv "# ${cl}")
file(COPY_FILE ${DATA}/tracks/track_database/fsds_competition_1_cones.csv ${WORK}/epfl_cones.csv)
run(0 o e check ${WORK}/epfl_cones.csv)
expect_contains("${o}" "all track rules met")
if(NOT e STREQUAL "")
  message(FATAL_ERROR "a complete EPFL pair should give no warning:\n${e}")
endif()

# Missing companions are warnings naming the default used.
file(COPY_FILE ${DATA}/tracks/track_database/fsds_competition_1_cones.csv ${WORK}/alone_cones.csv)
run(0 o e info ${WORK}/alone_cones.csv)
expect_contains("${e}" "fsd-track: warning: ${WORK}/alone_cones.csv: no EPFL centerline file (alone_center_line.csv)")
expect_contains("${e}" "the file gives no start pose; using one 0.30 m behind the start line through the big orange cones")
set(EXE ${SIM_EXE})
run(0 o e --track ${SRC}/tests/io/data/ring_no_car_start.csv --laps 1 --driver oracle --estimator off --slam off --quiet --out ${WORK}/sim_ring)
expect_contains("${e}" "fsd-sim: warning: ${SRC}/tests/io/data/ring_no_car_start.csv: the file gives no start pose; using one 0.30 m behind the start line through the big orange cones at (24.00, 0.00)")

# A valid track with shuffled boundary lists is valid, with a note (was: 38 m gaps, self-intersections).
set(EXE ${TRACK_EXE})
file(STRINGS ${DATA}/tracks/eufs_sim/comp_2021.csv rows)
list(GET rows 0 header)
list(SUBLIST rows 1 -1 body)
list(SORT body)  # by tag, then by the x text: far from driving order
string(REPLACE ";" "\n" body "${body}")
file(WRITE ${WORK}/shuffled.csv "${header}\n${body}\n")
run(0 o e check ${WORK}/shuffled.csv)
expect_contains("${o}" "all track rules met")
expect_contains("${o}" "note: left (blue) boundary list out of order (reordered)")
expect_contains("${o}" "note: right (yellow) boundary list out of order (reordered)")

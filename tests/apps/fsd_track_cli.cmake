# SPDX-License-Identifier: MIT
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# info --json on the built-in default and on a file: the keys and the counts.
run(0 o e info --json)
foreach(key blue yellow orange_small orange_big unknown closed left_length_m right_length_m min_width_m max_width_m)
  expect_contains("${o}" "\"${key}\":")
endforeach()
expect_contains("${o}" "\"blue\":82,\"yellow\":73")
run(0 o e info ${DATA}/tracks/eufs_sim/comp_2021.csv --json)
expect_contains("${o}" "\"blue\":156,\"yellow\":156,\"orange_small\":0,\"orange_big\":4")

# convert -> canonical -> info gives the same counts; plot writes a PNG.
run(0 o e convert ${DATA}/tracks/track_database/fsds_competition_1_cones.csv ${WORK}/epfl.csv)
run(0 o e info ${WORK}/epfl.csv --json)
expect_contains("${o}" "\"blue\":85,\"yellow\":85")
run(0 o e plot ${DATA}/tracks/pacsim/skidpad.yaml -o ${WORK}/skidpad.png)
if(NOT EXISTS ${WORK}/skidpad.png)
  message(FATAL_ERROR "plot did not write the PNG")
endif()

# Bad files: message naming the file and line on stderr, exit 2.
file(WRITE ${WORK}/broken.csv "tag,x,y,direction,x_variance,y_variance,xy_covariance\nblue,1,oops,0,0,0,0\n")
run(2 o e info ${WORK}/broken.csv)
expect_contains("${e}" "broken.csv:2: column 'y': 'oops' is not a number")
run(2 o e info ${WORK}/does_not_exist.yaml)
expect_contains("${e}" "cannot open file")
run(2 o e info builtin:Monza)
# Usage errors.
run(2 o e frobnicate)
expect_contains("${e}" "fsd-track: unknown command 'frobnicate'")
run(2 o e plot)
expect_contains("${e}" "fsd-track: plot needs --output")
run(2 o e plot -o)
expect_contains("${e}" "fsd-track: --output needs a value")

# Rules check: real layouts pass; a generated track passes; a hand-broken one fails (exit 3).
run(0 o e check)
expect_contains("${o}" "all track rules met")
run(0 o e generate 11 ${WORK}/gen11.csv)
run(0 o e check ${WORK}/gen11.csv)
file(WRITE ${WORK}/tiny.csv "fsd_track,1\nclosed,1\nstart,0,0,0\n")
# 4 cones per side on circles of radius 3 and 6 m: lap far too short, turn too tight.
file(APPEND ${WORK}/tiny.csv "cone,blue,0,3,0,0,0\ncone,blue,-3,0,0,0,0\ncone,blue,0,-3,0,0,0\ncone,blue,3,0,0,0,0\n")
file(APPEND ${WORK}/tiny.csv "cone,yellow,0,6,0,0,0\ncone,yellow,-6,0,0,0,0\ncone,yellow,0,-6,0,0,0\ncone,yellow,6,0,0,0,0\n")
run(3 o e check ${WORK}/tiny.csv)
# Centerline search closes the FSG19 lap.
run(0 o e centerline --json)
expect_contains("${o}" "\"closed\":true")
run(2 o e generate notanumber ${WORK}/x.csv)

# plan-local: one JSON line per pose; the EPFL start line looks straight up the first
# straight (+y), so the path's last point lies ~20 m ahead at x ~ 0; a pose with no cones
# in view reports that status; bad pose files and options are rejected.
file(WRITE ${WORK}/poses.csv "speed,x,y,heading\n3,-0.274,6.222,1.5708\n1,500,500,0\n")
run(0 o e plan-local ${DATA}/tracks/track_database/fsds_competition_1_cones.csv --poses ${WORK}/poses.csv --json)
string(REGEX MATCHALL "\n" lines "${o}")
list(LENGTH lines n_lines)
if(NOT n_lines EQUAL 2)
  message(FATAL_ERROR "plan-local: expected 2 JSON lines, got ${n_lines}:\n${o}")
endif()
expect_contains("${o}" "{\"i\":0,\"status\":\"end_of_gates\"")
expect_contains("${o}" "[-0.274,6.222],")
string(REGEX MATCH "\\[(-?[0-9.]+),([0-9.]+)\\]\\],\"time_us\"" last "${o}")
if(NOT last OR CMAKE_MATCH_1 GREATER 0.5 OR CMAKE_MATCH_1 LESS -0.5 OR CMAKE_MATCH_2 LESS 24.0)
  message(FATAL_ERROR "plan-local: the EPFL path should end ~20 m up the straight near x = 0:\n${o}")
endif()
expect_contains("${o}" "{\"i\":1,\"status\":\"no_gate_found\",\"cones\":0")
run(0 o e plan-local ${DATA}/tracks/track_database/fsds_competition_1_cones.csv --poses ${WORK}/poses.csv --colour-blind)
expect_contains("${o}" "1 of 2 poses gave a path")
file(WRITE ${WORK}/poses_bad.csv "x,y,heading\n1,nan,0\n")
run(2 o e plan-local --poses ${WORK}/poses_bad.csv)
expect_contains("${e}" "poses_bad.csv:2: 'y' is not a finite number")
file(WRITE ${WORK}/poses_nohead.csv "x,y\n1,2\n")
run(2 o e plan-local --poses ${WORK}/poses_nohead.csv)
expect_contains("${e}" "header has no column 'heading'")
run(2 o e plan-local)
run(2 o e plan-local --poses ${WORK}/poses.csv --fov-deg 0)
run(2 o e plan-local --poses ${WORK}/poses.csv --range-m abc)

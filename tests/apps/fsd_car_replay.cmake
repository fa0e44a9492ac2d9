# SPDX-License-Identifier: MIT
# fsd-sim --driver stack --record DIR, then fsd-car --replay DIR: the replay's command
# frames equal the recorded ones (fsd-car --compare-commands), a perturbed log does not,
# and bad record directories give errors naming the file and line.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)

# The cone frames a replay made from recorded camera frames must equal the recording's
# byte for byte, and there must be enough of them to mean something.
function(expect_same_cones recording replay)
  file(READ ${recording}/cones.csv recorded)
  file(READ ${replay}/cones.csv replayed)
  string(LENGTH "${recorded}" n)
  if(n LESS 5000 OR NOT recorded STREQUAL replayed)
    message(FATAL_ERROR "${replay}: the replay's cones differ from the recording's (or there are hardly any: ${n} bytes)")
  endif()
endfunction()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# One autocross lap of FSG19 with the full stack, recorded through the car's CAN mapping
# (seed 5: a run the stack finishes; see docs/car.md on record-mode runs).
execute_process(COMMAND ${SIM} --mission autocross --driver stack --seed 5 --record ${WORK}/rec --out ${WORK}/sim --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fsd-sim --record: exit ${rc}\n${o}\n${e}")
endif()
# The run ends when the true speed is below 0.05 m/s; the stack says "stopped" when its
# estimate is, which can be one step later: either phase after the mission, no fault.
expect_contains("${o}" "stack (through the car's CAN loop): phase stopp")
expect_contains("${o}" ", fault none (mission ")
expect_contains("${o}" "record: ${WORK}/rec")
foreach(f can.log cones.csv states.csv record.yaml fsd.dbc)
  if(NOT EXISTS ${WORK}/rec/${f})
    message(FATAL_ERROR "fsd-sim --record did not write ${f}")
  endif()
endforeach()

# The replay, as fast as possible on the log's clock.
run(0 o e --replay ${WORK}/rec --out ${WORK}/replay)
expect_contains("${o}" "stack: phase stopp")
expect_contains("${o}" ", fault none (mission ")
expect_contains("${o}" " 0 unknown_id")
message(STATUS "${o}")

run(0 o e --compare-commands ${WORK}/rec/fsd.dbc ${WORK}/rec/can.log ${WORK}/replay/can.log --tolerance 0)
expect_contains("${o}" "commands match")
message(STATUS "${o}")

# The comparison can fail: change the high byte of one Steer_Angle_Request (id 200, byte 1:
# a change of at least 256 LSB = 0.0256 rad) in the replay's log.
file(READ ${WORK}/replay/can.log log)
string(REGEX MATCH "\n\\(([0-9.]+)\\) can0 200#([0-9A-F][0-9A-F])([0-9A-F][0-9A-F])([0-9A-F]+)\n" line "${log}")
if(NOT line)
  message(FATAL_ERROR "no Steering_Command frame in the replay's log")
endif()
if(CMAKE_MATCH_3 STREQUAL "00")
  set(other "01")
else()
  set(other "00")
endif()
string(REPLACE "can0 200#${CMAKE_MATCH_2}${CMAKE_MATCH_3}${CMAKE_MATCH_4}" "can0 200#${CMAKE_MATCH_2}${other}${CMAKE_MATCH_4}"
       perturbed_line "${line}")
string(REPLACE "${line}" "${perturbed_line}" perturbed "${log}")
file(WRITE ${WORK}/perturbed.log "${perturbed}")
run(1 o e --compare-commands ${WORK}/rec/fsd.dbc ${WORK}/rec/can.log ${WORK}/perturbed.log)
expect_contains("${o}" "Steering_Command.Steer_Angle_Request")
# A log with a frame missing differs too.
string(REPLACE "${line}" "\n" shorter "${log}")
file(WRITE ${WORK}/shorter.log "${shorter}")
run(1 o e --compare-commands ${WORK}/rec/fsd.dbc ${WORK}/rec/can.log ${WORK}/shorter.log)
expect_contains("${o}" "mismatch")

# Bad input: no such directory, a malformed cones.csv line, a broken can.log line.
run(2 o e --replay ${WORK}/does-not-exist)
expect_contains("${e}" "is not a directory")
file(MAKE_DIRECTORY ${WORK}/bad)
foreach(f can.log record.yaml fsd.dbc)
  file(COPY ${WORK}/rec/${f} DESTINATION ${WORK}/bad)
endforeach()
file(WRITE ${WORK}/bad/cones.csv "frame,arrival_s,capture_s,cones,x_m,y_m,cov_xx_m2,cov_xy_m2,cov_yy_m2,colour\n0,10.0,9.99,1,2.0,oops,0.01,0,0.01,blue\n")
run(2 o e --replay ${WORK}/bad)
expect_contains("${e}" "cones.csv:2: malformed y_m 'oops'")
file(WRITE ${WORK}/bad/cones.csv "frame,arrival_s,capture_s,cones,x_m,y_m,cov_xx_m2,cov_xy_m2,cov_yy_m2,colour\n")
file(APPEND ${WORK}/bad/can.log "(99.000000) can0 1G0#00\n")
run(2 o e --replay ${WORK}/bad)
expect_contains("${e}" "can.log:")
file(REMOVE ${WORK}/bad/record.yaml)
run(2 o e --replay ${WORK}/bad)
expect_contains("${e}" "record.yaml")
run(2 o e --replay ${WORK}/rec --frobnicate)
expect_contains("${e}" "fsd-car: unknown argument '--frobnicate'")
run(2 o e --replay ${WORK}/rec --out)
expect_contains("${e}" "fsd-car: --out needs a value")
# An --out folder that cannot be made fails before the replay, naming it and why.
run(2 o e --replay ${WORK}/rec --out /proc/x)
expect_contains("${e}" "fsd-car: cannot create the folder /proc/x: ")
string(FIND "${o}" "wrote" pos)
if(NOT pos EQUAL -1)
  message(FATAL_ERROR "fsd-car --out /proc/x printed 'wrote':\n${o}")
endif()

# With the car's cameras (--perception camera): the stack's cones come from rendered
# frames through the car's own pipeline; the record holds the frames (DIR/cameras/left,
# right), and the replay makes the same cones from them (cones.csv byte for byte) and so
# the same commands. Acceleration: a short run (quarter-size images keep the record small).
execute_process(COMMAND ${SIM} --mission acceleration --perception camera --camera-scale 0.25 --record ${WORK}/rec_cam
                        --out ${WORK}/sim_cam --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fsd-sim --perception camera --record: exit ${rc}\n${o}\n${e}")
endif()
expect_contains("${o}" "rendered frames in cameras/")
expect_contains("${o}" "stopped inside the exit lane: yes")
expect_contains("${o}" "perception (the car's 2 mono cameras")
foreach(f cameras/left/timestamps.csv cameras/right/timestamps.csv cameras/left/frame_000010.png)
  if(NOT EXISTS ${WORK}/rec_cam/${f})
    message(FATAL_ERROR "fsd-sim --record with cameras did not write ${f}")
  endif()
endforeach()
file(READ ${WORK}/rec_cam/record.yaml meta)
expect_contains("${meta}" "camera_image_scale: 0.25")
run(0 o e --replay ${WORK}/rec_cam --out ${WORK}/replay_cam)
expect_contains("${o}" "from the recorded frames")
message(STATUS "${o}")
expect_same_cones(${WORK}/rec_cam ${WORK}/replay_cam)
run(0 o e --compare-commands ${WORK}/rec_cam/fsd.dbc ${WORK}/rec_cam/can.log ${WORK}/replay_cam/can.log --tolerance 0)
expect_contains("${o}" "commands match")
message(STATUS "${o}")
# A frame missing from the record: the replay names the image.
file(COPY ${WORK}/rec_cam/ DESTINATION ${WORK}/bad_cam)
file(REMOVE ${WORK}/bad_cam/cameras/right/frame_000003.png)
run(2 o e --replay ${WORK}/bad_cam --out ${WORK}/replay_bad_cam)
expect_contains("${e}" "camera 'right':")
expect_contains("${e}" "frame_000003.png")
file(REMOVE_RECURSE ${WORK}/rec_cam ${WORK}/bad_cam)  # ~70 MB of frames

# A recording made with the trained net: record.yaml names it, the net is copied beside the
# frames, and the replay runs it (the colour detector would find other cones).
execute_process(COMMAND ${SIM} --mission acceleration --perception camera --camera-scale 0.25 --detector net
                        --record ${WORK}/rec_net --out ${WORK}/sim_net --quiet
                RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fsd-sim --perception camera --detector net --record: exit ${rc}\n${o}\n${e}")
endif()
file(READ ${WORK}/rec_net/record.yaml meta)
expect_contains("${meta}" "camera_detector: centernet")
if(NOT EXISTS ${WORK}/rec_net/centernet.onnx)
  message(FATAL_ERROR "fsd-sim --record with --detector net did not copy the net to centernet.onnx")
endif()
run(0 o e --replay ${WORK}/rec_net --out ${WORK}/replay_net)
expect_same_cones(${WORK}/rec_net ${WORK}/replay_net)
file(REMOVE ${WORK}/rec_net/centernet.onnx)
run(2 o e --replay ${WORK}/rec_net --out ${WORK}/replay_net_missing)
expect_contains("${e}" "centernet.onnx")
file(REMOVE_RECURSE ${WORK}/rec_net)

# --run on a candump log (the configuration's can.log, as fast as possible): the loop
# ticks on the frames' stamps and logs rx + tx. Cameras are not wired into --run yet, so
# the stack gets no cones and stops with no_path: asserted, so that this test changes
# when they are.
file(WRITE ${WORK}/run.yaml "can:\n  log: rec/can.log\n  dbc: rec/fsd.dbc\n  replay:\n    original_timing: false\nmission:\n  kind: autocross\n")
run(0 o e --run ${WORK}/run.yaml --out ${WORK}/run)
expect_contains("${o}" " 0 unknown_id")
file(READ ${WORK}/run/states.csv states)
expect_contains("${states}" ",stopping,no_path,")
file(READ ${WORK}/run/can.log runlog)
expect_contains("${runlog}" " can0 200#")

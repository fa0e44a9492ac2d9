# SPDX-License-Identifier: MIT
# Outputs only where the user says, each checked before the work starts
# (docs/architecture.md, "Command-line conventions"): an output path that cannot be written exits 2 at once with
# a message naming the path and the reason, and no "wrote X" is printed unless X was
# closed without error. -DEBS -DSIM -DTRACK -DDATASET (the apps) -DWORK (a scratch folder).
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/cwd)

function(expect_missing text what)
  string(FIND "${text}" "${what}" pos)
  if(NOT pos EQUAL -1)
    message(FATAL_ERROR "did not expect '${what}' in:\n${text}")
  endif()
endfunction()

# Runs EXE with ARGN in ${WORK}/cwd, expects exit 2, stderr holding `message` and nothing
# else, nothing on stdout. The check belongs before the work: a run that started would
# print its progress (stderr) or its results (stdout) first. Wall time is no evidence on a
# shared machine, so it is not measured.
function(expect_output_refused exe message)
  execute_process(COMMAND ${exe} ${ARGN} WORKING_DIRECTORY ${WORK}/cwd RESULT_VARIABLE rc
                  OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 60)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "${exe} ${ARGN}: exit ${rc}, expected 2\nstdout: ${o}\nstderr: ${e}")
  endif()
  expect_contains("${e}" "${message}")
  string(REGEX MATCHALL "\n" lines "${e}")
  list(LENGTH lines n)
  if(NOT o STREQUAL "" OR n GREATER 1)
    message(FATAL_ERROR "${exe} ${ARGN}: refused its output after starting the work (the check belongs "
                        "before it)\nstdout: ${o}\nstderr: ${e}")
  endif()
endfunction()

# fsd-ebs: a trace CSV under /proc, in a missing folder, on a full disk.
set(fault --fault front.manual_valve:wrong_position)
set(EXE ${EBS})
expect_output_refused(${EBS} "fsd-ebs: cannot write /proc/x.csv: " ${fault} --trace-csv /proc/x.csv)
expect_output_refused(${EBS} "fsd-ebs: cannot write ${WORK}/missing/x.csv: the folder ${WORK}/missing does not exist"
                      ${fault} --trace-csv ${WORK}/missing/x.csv)
expect_output_refused(${EBS} "fsd-ebs: cannot write /proc/x.png: " ${fault} --png /proc/x.png)
expect_output_refused(${EBS} "fsd-ebs: cannot write /proc/coverage.csv: " --max-faults 1 --quiet --csv /proc/coverage.csv)
expect_output_refused(${EBS} "fsd-ebs: cannot write ${WORK}/cwd: it is a folder" --max-faults 1 --quiet --json ${WORK}/cwd)
# /dev/full opens, but the data cannot be written: no "wrote", exit 2, the reason named.
run(2 o e ${fault} --trace-csv /dev/full)
expect_contains("${e}" "fsd-ebs: cannot write /dev/full: No space left on device")
expect_missing("${o}" "wrote")
# Without an output flag nothing is written, into the current folder least of all.
execute_process(COMMAND ${EBS} --max-faults 1 --quiet WORKING_DIRECTORY ${WORK}/cwd RESULT_VARIABLE rc OUTPUT_VARIABLE o)
execute_process(COMMAND ${EBS} ${fault} WORKING_DIRECTORY ${WORK}/cwd RESULT_VARIABLE rc2 OUTPUT_VARIABLE o2)
file(GLOB written ${WORK}/cwd/*)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0 OR written)
  message(FATAL_ERROR "fsd-ebs without output flags: exit ${rc} / ${rc2}, wrote '${written}'\n${o}\n${o2}")
endif()
expect_missing("${o}${o2}" "wrote")
# With a flag the file is written and named.
run(0 o e ${fault} --trace-csv ${WORK}/trace.csv)
expect_contains("${o}" "wrote ${WORK}/trace.csv")

# fsd-sim: --out and --record under /proc fail before the simulation (which takes far
# longer than the second allowed), naming the folder and the reason.
set(EXE ${SIM})
expect_output_refused(${SIM} "fsd-sim: cannot create the folder /proc/x: cannot write to the folder /proc: " --out /proc/x)
expect_output_refused(${SIM} "fsd-sim: cannot create the folder /proc/a/b: cannot write to the folder /proc: " --out /proc/a/b)
expect_output_refused(${SIM} "fsd-sim: cannot create the folder /proc/rec: " --laps 1 --record /proc/rec --out ${WORK}/sim)
expect_output_refused(${SIM} "fsd-sim: cannot create the folder ${WORK}/trace.csv: ${WORK}/trace.csv is not a folder" --out ${WORK}/trace.csv)

# fsd-sim's usage errors: exit 2, the message on stderr.
run(2 o e --out)
expect_contains("${e}" "fsd-sim: --out needs a value")
run(2 o e --laps abc)
expect_contains("${e}" "fsd-sim: --laps must be an integer in [1, 1000]")

# fsd-track: OUT and -o are checked before the track is read or generated.
set(EXE ${TRACK})
expect_output_refused(${TRACK} "fsd-track: cannot write /proc/x.csv: " convert builtin:FSG19 /proc/x.csv)
expect_output_refused(${TRACK} "fsd-track: cannot write ${WORK}/missing/x.png: the folder ${WORK}/missing does not exist"
                      plot -o ${WORK}/missing/x.png)
expect_output_refused(${TRACK} "fsd-track: cannot write /proc/g.csv: " generate 7 /proc/g.csv)

# fsd-dataset: render's folder and evaluate's --json before any frame is rendered.
if(DATASET)
  set(EXE ${DATASET})
  expect_output_refused(${DATASET} "fsd-dataset: cannot create the folder /proc/r: " render --out /proc/r --frames 1)
  expect_output_refused(${DATASET} "fsd-dataset: cannot write /proc/e.json: " evaluate --model ${MODEL} --frames 1 --json /proc/e.json)
endif()

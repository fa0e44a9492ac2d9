# SPDX-License-Identifier: MIT
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

# Campaign up to double faults, JSON on stdout (the text report goes to stderr then):
# every single and double fault is covered with two sensors per circuit.
run(0 o e --max-faults 2 --json - --quiet --csv ${WORK}/coverage.csv)
expect_contains("${o}" "\"single\":{\"total\":68,\"detected\":66,")
expect_contains("${o}" "\"safe\":2,\"unsafe\":0}")
expect_contains("${o}" "\"double\":{\"total\":2186,")
expect_contains("${o}" "\"undetected_unsafe\":[]")
string(FIND "${o}" "Coverage by fault count" pos)
if(NOT pos EQUAL -1)
  message(FATAL_ERROR "--json - must keep stdout pure JSON:\n${o}")
endif()
if(NOT EXISTS ${WORK}/coverage.csv)
  message(FATAL_ERROR "--csv did not write the coverage table")
endif()

# With one sensor per circuit the known blind spot appears (manual valve in the wrong
# position + the line sensor stuck low: undetected in a manual start).
run(0 o e --max-faults 2 --one-sensor --json - --quiet --csv ${WORK}/coverage1.csv)
expect_contains("${o}" "\"front.manual_valve:wrong_position+front.line_sensor:constant_low\"")
expect_contains("${o}" "\"tank_sensor_fitted\":false")

# One fault set: the check-up catches the closed manual valve; trace and plot are written.
run(0 o e --fault front.manual_valve:wrong_position --png ${WORK}/ebs.png --trace-csv ${WORK}/trace.csv)
expect_contains("${o}" "outcome: detected_checkup")
expect_contains("${o}" "step pressurise: tank_pressure_low (front circuit)")
foreach(f ebs.png trace.csv)
  if(NOT EXISTS ${WORK}/${f})
    message(FATAL_ERROR "fsd-ebs did not write ${f}")
  endif()
endforeach()

# Bad input names what was wrong, exit 2.
# An empty fault set is an error, not the whole campaign (run() would drop the "").
execute_process(COMMAND ${EXE} --fault "" RESULT_VARIABLE rc OUTPUT_VARIABLE o ERROR_VARIABLE e TIMEOUT 10)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "fsd-ebs --fault '': exit ${rc}, expected 2\nstderr: ${e}")
endif()
expect_contains("${e}" "--fault needs a fault set")
run(2 o e --fault bogus:mode)
expect_contains("${e}" "fault 'bogus:mode' is not of the form circuit.part:mode")
run(2 o e --fault front.regulator:melted)
run(2 o e --max-faults 9)
expect_contains("${e}" "--max-faults must be an integer in [1, 4]")
run(2 o e --frob)
expect_contains("${e}" "unknown argument '--frob'")
run(2 o e --csv)
expect_contains("${e}" "fsd-ebs: --csv needs a value")
run(2 o e --threads abc)
expect_contains("${e}" "fsd-ebs: --threads must be an integer in [0, 4096] (0: all cores), got 'abc'")
run(2 o e --max-faults 2x)
expect_contains("${e}" "fsd-ebs: --max-faults must be an integer in [1, 4], got '2x'")

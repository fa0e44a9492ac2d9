# SPDX-License-Identifier: MIT
# fsd-sim --perception camera with the stack (the default driver) and each cone detector:
# the car's pipeline runs the detector asked for, says so on stdout and in summary.json,
# and the stack drives the acceleration run to its end without hitting a cone.
# -DEXE (fsd-sim) -DWORK (a scratch folder).
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})

foreach(case "classical;colour" "net;CenterNet")
  list(GET case 0 flag)
  list(GET case 1 name)
  run(0 o e --mission acceleration --perception camera --detector ${flag} --out ${WORK}/${flag})
  expect_contains("${o}" "perception (the car's 2 mono cameras, ${name} detector + ConeFitter)")
  expect_contains("${o}" "finished |")
  expect_contains("${o}" "DOO 0, off-course 0")
  file(READ ${WORK}/${flag}/summary.json summary)
  string(JSON detector GET "${summary}" perception detector)
  string(JSON cones GET "${summary}" perception cones)
  if(NOT detector STREQUAL "${name}" OR cones LESS 100)
    message(FATAL_ERROR "--detector ${flag}: summary.json perception.detector '${detector}', ${cones} cones")
  endif()
endforeach()

# A model file that does not exist is bad input naming it; nothing is written.
run(2 o e --mission acceleration --perception camera --detector net --model ${WORK}/none.onnx --out ${WORK}/bad)
expect_contains("${e}" "${WORK}/none.onnx")
if(EXISTS ${WORK}/bad)
  message(FATAL_ERROR "a missing model still wrote ${WORK}/bad")
endif()

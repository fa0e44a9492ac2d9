# SPDX-License-Identifier: MIT
# fsd-campaign: bad campaign files fail before any case runs (file, line, key; exit 2,
# nothing written), usage errors (2), slurm --dry-run's script, report's exit code.
include(${CMAKE_CURRENT_LIST_DIR}/cli_helpers.cmake)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(expect_refused name yaml message)
  file(WRITE ${WORK}/${name}.yaml "${yaml}")
  run(2 o e run ${WORK}/${name}.yaml --out ${WORK}/out-${name} --fsd-sim ${SIM})
  expect_contains("${e}" "${message}")
  if(EXISTS ${WORK}/out-${name})
    message(FATAL_ERROR "${name}: the output folder was created although the campaign file is bad")
  endif()
endfunction()
expect_refused(unknown_key "layouts:\n  - builtin: FSG19\ncriteria:\n  max_doo: 0\n  max_lap_ration: 1.2\n"
               "${WORK}/unknown_key.yaml:5: criteria.max_lap_ration: unknown key")
expect_refused(missing_layout "layouts:\n  - builtin: FSG19\n  - file: tracks/nowhere.csv\n"
               "${WORK}/missing_layout.yaml:3: layouts[1].file: no such track file 'tracks/nowhere.csv'")
expect_refused(invalid_value "layouts:\n  - builtin: FSG19\nsim:\n  laps: ten\n"
               "${WORK}/invalid_value.yaml:4: sim.laps: expected an integer in [1, 1000], got 'ten'")
expect_refused(bad_seeds "layouts:\n  - generator: random\n    seeds: 20-1\n"
               "${WORK}/bad_seeds.yaml:3: layouts[0].seeds: the seeds '20-1' must lie in [0, 2147483647] with A <= B")
run(2 o e run ${WORK}/does_not_exist.yaml --out ${WORK}/x --fsd-sim ${SIM})
expect_contains("${e}" "does_not_exist.yaml: cannot open the campaign file")
run(2 o e report ${WORK})
expect_contains("${e}" "campaign.json: no campaign here")

# Usage errors.
run(2 o e)
expect_contains("${e}" "fsd-campaign: missing command (one of: run, report, slurm)")
run(2 o e frobnicate)
expect_contains("${e}" "fsd-campaign: unknown command 'frobnicate'")
run(2 o e run ${WORK}/unknown_key.yaml)
expect_contains("${e}" "fsd-campaign: run needs --out")
run(2 o e run ${WORK}/unknown_key.yaml --out ${WORK}/x -j 0)
expect_contains("${e}" "--jobs must be an integer in [1, 4096], got '0'")
run(2 o e run ${WORK}/unknown_key.yaml --out ${WORK}/x -j abc)
expect_contains("${e}" "--jobs")
run(0 o e --help)
expect_contains("${o}" "slurm")

# slurm --dry-run: the manifest and the job array, nothing submitted.
file(WRITE ${WORK}/seven.yaml "layouts:\n  - builtin: FSG19\nsensor_seeds: 1-7\nsim:\n  laps: 1\n")
run(2 o e run ${WORK}/seven.yaml --out ${WORK}/x --fsd-sim ${WORK}/no-such-sim)
expect_contains("${e}" "--fsd-sim: '${WORK}/no-such-sim' is not an executable")
# An output folder that cannot be made: exit 2 before any case, naming it and why.
run(2 o e run ${WORK}/seven.yaml --out /proc/x --fsd-sim ${SIM})
expect_contains("${e}" "fsd-campaign: cannot create the folder /proc/x: ")
run(2 o e slurm ${WORK}/seven.yaml --out /proc/x --dry-run --fsd-sim ${SIM})
expect_contains("${e}" "fsd-campaign: cannot create the folder /proc/x/slurm: ")
run(0 o e slurm ${WORK}/seven.yaml --out ${WORK}/slurm-out --chunk 3 --partition debug --dry-run --fsd-sim ${SIM})
expect_contains("${o}" "7 cases in 3 array tasks")
file(READ ${WORK}/slurm-out/slurm/campaign.sbatch script)
expect_contains("${script}" "#SBATCH --array=0-2\n")
expect_contains("${script}" "#SBATCH --partition=debug\n")
expect_contains("${script}" " run ${WORK}/seven.yaml --out ${WORK}/slurm-out --only \"$first..$last\"")
if(NOT EXISTS ${WORK}/slurm-out/campaign.json OR EXISTS ${WORK}/slurm-out/cases)
  message(FATAL_ERROR "slurm --dry-run: expected campaign.json and no case")
endif()
# report on a campaign none of whose cases ran: every case "not run", exit 1.
run(1 o e report ${WORK}/slurm-out)
expect_contains("${o}" "0 of 7 cases passed (0.0 %), 0 failed, 0 fsd-sim errors, 7 not run")

# One real case whose lap 1 cannot meet its limit: report exits 1 and names the reason.
file(WRITE ${WORK}/strict.yaml "layouts:\n  - builtin: FSG19\nsim:\n  laps: 1\ncriteria:\n  max_lap1_ratio: 0.5\n")
run(0 o e run ${WORK}/strict.yaml --out ${WORK}/strict --fsd-sim ${SIM})
expect_contains("${o}" "1 of 1 cases run")
run(1 o e report ${WORK}/strict)
expect_contains("${o}" "0 of 1 cases passed")
expect_contains("${o}" "lap 1 ratio")
file(READ ${WORK}/strict/results.csv csv)
expect_contains("${csv}" "0,FSG19_trackdrive_s1,FSG19,trackdrive,1,0,,fail,lap 1 ratio (lap 1 ")
foreach(f results.md timings.csv campaign.png cases/FSG19_trackdrive_s1/summary.json cases/FSG19_trackdrive_s1/command.txt)
  if(NOT EXISTS ${WORK}/strict/${f})
    message(FATAL_ERROR "missing ${WORK}/strict/${f}")
  endif()
endforeach()
# Run again: the case is done and is not rerun.
run(0 o e run ${WORK}/strict.yaml --out ${WORK}/strict --fsd-sim ${SIM})
expect_contains("${o}" "0 of 1 cases run")
expect_contains("${o}" "1 done before")

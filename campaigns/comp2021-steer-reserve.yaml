# The planned_steer_fraction sweep of docs/missions.md ("A steering reserve in the racing
# plan"): comp_2021, trackdrive 10 laps, sensor seeds 1-40, the MPC's planned steering
# fraction from 1.0 down to 0.75 (360 cases). The fraction is a key of the simulator profile
# (config.*): this campaign needs fsd-sim --config with the stack's control keys.
#   fsd-campaign run campaigns/comp2021-steer-reserve.yaml --out out/steer && fsd-campaign report out/steer
name: comp2021-steer-reserve
description: comp_2021 trackdrive, seeds 1-40, planned_steer_fraction 1.0 ... 0.75
mission: trackdrive
sim:
  laps: 10
layouts:
  - file: ../data/tracks/eufs_sim/comp_2021.csv
sensor_seeds: 1-40
sweep:
  config.stack.control.planned_steer_fraction: [1.0, 0.97, 0.96, 0.95, 0.93, 0.9, 0.85, 0.8, 0.75]
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25

# EUFS comp_2021, trackdrive 10 laps, sensor seeds 1-80 (docs/missions.md: "The take-over
# lap" and "After the gate-tree retune"; README: "1-2 of 80 sensor seeds"). For the 81-160
# row of that table, set sensor_seeds: 81-160.
#   fsd-campaign run campaigns/comp2021-80.yaml --out out/comp80 && fsd-campaign report out/comp80
name: comp2021-80
description: EUFS comp_2021 trackdrive, 10 laps, sensor seeds 1-80
mission: trackdrive
sim:
  laps: 10
layouts:
  - file: ../data/tracks/eufs_sim/comp_2021.csv
sensor_seeds: 1-80
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25

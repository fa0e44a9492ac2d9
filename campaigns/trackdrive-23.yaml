# The issue's 23-track trackdrive set at sensor seed N (docs/missions.md, "The issue's
# 23-track set with fsd-sim"): FSG19, EUFS comp_2021, fsds_competition_1 at seed 1 and the
# generated tracks random 1-20 at their own seed (fsd-sim --track random --seed N).
#   fsd-campaign run campaigns/trackdrive-23.yaml --out out/td23 && fsd-campaign report out/td23
name: trackdrive-23
description: trackdrive, 10 laps, the 23-track set at sensor seed N
mission: trackdrive
sim:
  laps: 10
layouts:
  - file: ../data/tracks/pacsim/FSG19.yaml
  - file: ../data/tracks/eufs_sim/comp_2021.csv
  - file: ../data/tracks/track_database/fsds_competition_1_cones.csv
  - generator: random
    seeds: 1-20
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6     # the mapping lap against the flying-lap QSS bound
  max_lap_ratio: 1.25     # laps 2-10

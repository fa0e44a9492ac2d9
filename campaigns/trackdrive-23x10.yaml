# The 23-track trackdrive set over ten sensor seeds, 230 runs (docs/missions.md, "The
# mapping lap's map, and a faster sight stop" and README): sensor seeds N + 0, 100, ..., 900
# with N = 1 for the three track files and N = the track seed for random 1-20 (the
# generated tracks stay the same: fsd-sim --track generated:classic:N --seed S).
#   fsd-campaign run campaigns/trackdrive-23x10.yaml --out out/td230 && fsd-campaign report out/td230
name: trackdrive-23x10
description: trackdrive, 10 laps, the 23-track set at sensor seeds N + 0, 100, ..., 900 (230 runs)
mission: trackdrive
sim:
  laps: 10
layouts:
  - file: ../data/tracks/pacsim/FSG19.yaml
  - file: ../data/tracks/eufs_sim/comp_2021.csv
  - file: ../data/tracks/track_database/fsds_competition_1_cones.csv
  - generator: random
    seeds: 1-20
sensor_seed_offsets: [0, 100, 200, 300, 400, 500, 600, 700, 800, 900]
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25

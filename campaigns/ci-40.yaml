# CI's release-stage campaign (.ci/run): 40 short cases (trackdrive, 2 laps: the mapping
# lap and one MPC lap) on 20 layouts at two sensor seeds, about 3 minutes on 2 cores.
name: ci-40
description: trackdrive 2 laps, 20 layouts x 2 sensor seeds
mission: trackdrive
sim:
  laps: 2
layouts:
  - file: ../data/tracks/pacsim/FSG19.yaml
  - file: ../data/tracks/eufs_sim/comp_2021.csv
  - file: ../data/tracks/track_database/fsds_competition_1_cones.csv
  - generator: random
    seeds: 1-17
sensor_seed_offsets: [0, 100]
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25

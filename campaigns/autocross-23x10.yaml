# Autocross (one lap, the mapping lap) on the 23-track set over ten sensor seeds, 230 runs
# (docs/missions.md: "Autocross over the same 230 runs"; offset 0 alone is the 23-track
# autocross table at sensor seed N).
#   fsd-campaign run campaigns/autocross-23x10.yaml --out out/ac230 && fsd-campaign report out/ac230
name: autocross-23x10
description: autocross on the 23-track set at sensor seeds N + 0, 100, ..., 900 (230 runs)
mission: autocross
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

# The 44-run check of docs/missions.md ("The other tracks, the same command"; "The 44-run
# set"): FSG19, comp_2021 and fsds_competition_1 at sensor seeds 1-8, random 1-20 at their
# own seed; trackdrive, 10 laps.
#   fsd-campaign run campaigns/trackdrive-44.yaml --out out/td44 && fsd-campaign report out/td44
name: trackdrive-44
description: trackdrive, 10 laps, three track files at seeds 1-8 and random 1-20
mission: trackdrive
sim:
  laps: 10
layouts:
  - file: ../data/tracks/pacsim/FSG19.yaml
    sensor_seeds: 1-8
  - file: ../data/tracks/eufs_sim/comp_2021.csv
    sensor_seeds: 1-8
  - file: ../data/tracks/track_database/fsds_competition_1_cones.csv
    sensor_seeds: 1-8
  - generator: random
    seeds: 1-20
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25

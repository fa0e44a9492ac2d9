# The first campaign to run: six short cases (1-2 laps) that finish in under a minute on
# two cores, one of each kind of layout and mission.
#   fsd-campaign run campaigns/smoke.yaml --out out/smoke && fsd-campaign report out/smoke
name: smoke
description: six short cases, one of each layout kind and mission
missions: [trackdrive]
sim:
  laps: 2            # trackdrive cases only
layouts:
  - file: ../data/tracks/pacsim/FSG19.yaml
    sensor_seeds: [1, 2]
  - generator: random
    seeds: 5
  - file: ../data/tracks/eufs_sim/comp_2021.csv
    missions: [autocross]
  - handbook: true
    missions: [acceleration, skidpad]
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25

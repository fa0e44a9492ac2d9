# The generalisation suite (fsd/sim/track_families.hpp, docs/sim-tracks.md): 200 generated
# layouts, 25 per family at layout seeds 1000-1024, trackdrive 10 laps, sensor seeds 1-3,
# against the new-venue bounds of docs/sim-tracks.md.
name: generalisation-200x3
description: generalisation suite, trackdrive 10 laps, sensor seeds 1-3
mission: trackdrive
sim:
  laps: 10
layouts:
  - generator: classic
    seeds: 1000-1024
  - generator: wide
    seeds: 1000-1024
  - generator: sparse
    seeds: 1000-1024
  - generator: hairpins
    seeds: 1000-1024
  - generator: timing_ahead
    seeds: 1000-1024
  - generator: stray_cones
    seeds: 1000-1024
  - generator: shuffled
    seeds: 1000-1024
  - generator: mixed
    seeds: 1000-1024
sensor_seeds: 1-3
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.15
  max_mpc_restarts: 0

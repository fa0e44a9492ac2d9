# The sensor-fault table of docs/missions.md ("Fault scenarios", FSG19, 10 laps):
# GNSS outages in racing and in the mapping lap, a GSS outage, false cones, colour errors.
# Each profile is an fsd-sim --config file (campaigns/profiles/). For statistics over
# sensor seeds, widen sensor_seeds (e.g. 1-10).
#   fsd-campaign run campaigns/sensor-faults.yaml --out out/faults && fsd-campaign report out/faults
name: sensor-faults
description: FSG19 trackdrive, 10 laps, one sensor fault per profile
mission: trackdrive
sim:
  laps: 10
layouts:
  - file: ../data/tracks/pacsim/FSG19.yaml
sensor_seeds: 1
profiles:
  - profiles/gnss-outage-racing.yaml
  - profiles/gnss-outage-mapping.yaml
  - profiles/gss-outage.yaml
  - profiles/false-positives.yaml
  - profiles/colour-confusion.yaml
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 1.6
  max_lap_ratio: 1.25

# The sensor-fault table's two rows with GNSS and GSS lost together (docs/missions.md): the
# stack slows to 5 m/s until they return, so the lap of the outage may take up to 2 x the
# QSS bound (StackMissions.SensorFaultsFinishWithoutHittingCones asserts the same).
#   fsd-campaign run campaigns/sensor-faults-both-lost.yaml --out out/faults2 && fsd-campaign report out/faults2
name: sensor-faults-both-lost
description: FSG19 trackdrive, 10 laps, GNSS and GSS lost together
mission: trackdrive
sim:
  laps: 10
layouts:
  - file: ../data/tracks/pacsim/FSG19.yaml
sensor_seeds: 1
profiles:
  - profiles/gnss-gss-outage-racing.yaml
  - profiles/gnss-gss-outage-mapping.yaml
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0
  max_lap1_ratio: 2.0
  max_lap_ratio: 2.0

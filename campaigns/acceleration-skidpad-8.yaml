# Acceleration and skidpad on the handbook layouts over sensor seeds 1-8 (docs/missions.md,
# "fsd-sim skidpad on seeds 1-8: timed laps 1.043-1.047 x"; acceleration 0.965 x its bound).
#   fsd-campaign run campaigns/acceleration-skidpad-8.yaml --out out/accskid && fsd-campaign report out/accskid
name: acceleration-skidpad-8
description: acceleration and skidpad (handbook layouts), sensor seeds 1-8
missions: [acceleration, skidpad]
layouts:
  - handbook: true
sensor_seeds: 1-8
criteria:
  finished: true
  max_doo: 0
  max_off_course: 0

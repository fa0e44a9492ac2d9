# fsd-sim profile "harsh": a poor perception day (glare, dirty lenses, a busy paddock
# beside the track). Only the keys that differ from the built-in configuration
# (config/sim/default.yaml) are set; run with fsd-sim --config config/sim/harsh.yaml.

detector:
  near_camera:
    # twice the built-in radial noise (0.15 m at 10 m, floor 0.02 m)
    range_sigma_ref_m: 0.3
    range_sigma_min_m: 0.04
    # one visible cone in five is not reported
    miss_probability: 0.2
  stereo_camera:
    # twice the built-in radial noise (0.4 m at 20 m, floor 0.03 m)
    range_sigma_ref_m: 0.8
    range_sigma_min_m: 0.06
    miss_probability: 0.2
  # colour classification fails on a sixth of the detections
  color_unknown_probability: 0.15
  color_confusion_probability: 0.04
  # on average 1.5 false cones per frame (spectators' cones, reflections)
  false_positive_mean_per_frame: 1.5

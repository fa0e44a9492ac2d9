# fsd-sim --config profile: 1.5 false cones per detector frame (~14 % of the detections).
sensors:
  cones:
    false_positive_mean_per_frame: 1.5

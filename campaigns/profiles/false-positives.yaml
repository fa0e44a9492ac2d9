# fsd-sim --config profile: 1.5 false cones per detector frame (~14 % of the detections).
detector:
  false_positive_mean_per_frame: 1.5

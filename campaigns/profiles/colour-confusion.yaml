# fsd-sim --config profile: 30 % of the detections reported as another cone colour.
sensors:
  cones:
    color_confusion_probability: 0.3

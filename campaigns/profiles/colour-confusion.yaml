# fsd-sim --config profile: 30 % of the detections reported as another cone colour.
detector:
  color_confusion_probability: 0.3

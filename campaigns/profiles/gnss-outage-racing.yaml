# fsd-sim --config profile: no GNSS from 50 to 70 s (racing laps 3-4 on FSG19).
# Keys are fsd::sim::RunOptions' fields (sensors = SensorSuiteOptions).
sensors:
  gnss:
    schedule:
      outages:
        - {start_s: 50.0, end_s: 70.0}

# fsd-sim --config profile: no GNSS from 10 to 25 s (the mapping lap).
sensors:
  gnss:
    schedule:
      outages:
        - {start_s: 10.0, end_s: 25.0}

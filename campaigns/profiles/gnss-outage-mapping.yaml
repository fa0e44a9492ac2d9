# fsd-sim --config profile: no GNSS from 10 to 25 s (the mapping lap).
sensors:
  gnss:
    schedule:
      outages: [[10.0, 25.0]]   # [start_s, end_s]

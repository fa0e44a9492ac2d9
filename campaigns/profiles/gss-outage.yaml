# fsd-sim --config profile: no ground-speed sensor from 50 to 70 s (a wet patch).
sensors:
  gss:
    schedule:
      outages: [[50.0, 70.0]]   # [start_s, end_s]

# fsd-sim --config profile: no ground-speed sensor from 50 to 70 s (a wet patch).
sensors:
  gss:
    schedule:
      outages:
        - {start_s: 50.0, end_s: 70.0}

# fsd-sim --config profile: GNSS and GSS both lost from 10 to 25 s (the mapping lap).
sensors:
  gnss:
    schedule:
      outages:
        - {start_s: 10.0, end_s: 25.0}
  gss:
    schedule:
      outages:
        - {start_s: 10.0, end_s: 25.0}

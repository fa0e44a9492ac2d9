# fsd-sim --config profile: GNSS and GSS both lost from 50 to 70 s (racing); the stack
# slows down to its both-lost speed for that lap.
sensors:
  gnss:
    schedule:
      outages:
        - {start_s: 50.0, end_s: 70.0}
  gss:
    schedule:
      outages:
        - {start_s: 50.0, end_s: 70.0}

# fsd-sim --config profile: GNSS and GSS both lost from 50 to 70 s (racing); the stack
# slows down to its both-lost speed for that lap.
sensors:
  gnss:
    schedule:
      outages: [[50.0, 70.0]]   # [start_s, end_s]
  gss:
    schedule:
      outages: [[50.0, 70.0]]   # [start_s, end_s]

# fsd-sim --config profile: no GNSS from 50 to 70 s (racing laps 3-4 on FSG19).
# Keys: config/sim/default.yaml (docs/sim.md, the simulator's configuration file).
sensors:
  gnss:
    schedule:
      outages: [[50.0, 70.0]]   # [start_s, end_s]

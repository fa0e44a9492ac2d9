mission:
  # the mission (discipline); laps and distances below default to its rules values {acceleration, skidpad, autocross, trackdrive, ebs_test, inspection}; default trackdrive
  kind: trackdrive
  # laps to drive (lap events; skidpad: 4); default 10
  laps: 10
  # distance to the finish line (acceleration, EBS test) [m]; default 0.0
  finish_distance_m: 0.0
  # EBS test: trigger the EBS at this speed [m/s]; default 11.11111111111111
  ebs_test_speed_mps: 11.11111111111111
  # inspection: run time [s]; default 0.0
  duration_s: 0.0
  # AS state machine timing (rules)
  state_machine:
    # time in AS Ready before Go is accepted [s]; default 5.0
    ready_min_s: 5.0
    # no motion for this long after entering AS Driving [s]; default 3.0
    driving_hold_s: 3.0

# vehicle state EKF (fsd::estimation::VehicleEkfOptions)

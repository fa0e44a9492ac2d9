sensors:
  # inertial measurement unit
  imu:
    # IMU position
    position:
      # IMU: x (forward) in the vehicle frame [m]; default 0.0
      x_m: 0.0
      # IMU: y (left) [m]; default 0.0
      y_m: 0.0
      # IMU: z (up, above the ground) [m]; default 0.3
      z_m: 0.3
    # IMU axes rotated about vehicle x [rad]; default 0.0
    roll_rad: 0.0
    # IMU axes rotated about vehicle y [rad]; default 0.0
    pitch_rad: 0.0
    # IMU axes rotated about vehicle z [rad]; default 0.0
    yaw_rad: 0.0
  # GNSS receiver antennas
  gnss:
    # primary (position) antenna
    antenna:
      # primary antenna: x (forward) in the vehicle frame [m]; default 0.0
      x_m: 0.0
      # primary antenna: y (left) [m]; default 0.0
      y_m: 0.0
      # primary antenna: z (up, above the ground) [m]; default 1.1
      z_m: 1.1
    # second antenna of the dual-antenna heading
    secondary_antenna:
      # secondary antenna: x (forward) in the vehicle frame [m]; default -0.6
      x_m: -0.6
      # secondary antenna: y (left) [m]; default 0.0
      y_m: 0.0
      # secondary antenna: z (up, above the ground) [m]; default 1.1
      z_m: 1.1
  # optical ground-speed sensor
  gss:
    # GSS position (its velocity is measured here)
    position:
      # GSS: x (forward) in the vehicle frame [m]; default -0.6
      x_m: -0.6
      # GSS: y (left) [m]; default 0.0
      y_m: 0.0
      # GSS: z (up, above the ground) [m]; default 0.3
      z_m: 0.3
    # GSS x axis relative to vehicle x [rad]; default 0.0
    yaw_rad: 0.0

# the CAN bus

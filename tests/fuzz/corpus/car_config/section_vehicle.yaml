vehicle:
  # mass with driver kit and autonomous system [kg]; default 230.0
  mass_kg: 230.0
  # yaw moment of inertia [kg m^2]; default 110.0
  yaw_inertia_kgm2: 110.0
  # CG to front axle [m]; default 0.8
  lf_m: 0.8
  # CG to rear axle [m]; default 0.73
  lr_m: 0.73
  # track width [m]; default 1.22
  track_width_m: 1.22
  # front axle to front wing [m] (footprint for cone hits); default 0.55
  front_overhang_m: 0.55
  # rear axle to the rear of the car [m]; default 0.45
  rear_overhang_m: 0.45
  # overall width [m]; default 1.45
  overall_width_m: 1.45
  # gravitational acceleration [m/s^2]; default 9.81
  gravity_mps2: 9.81
  # Pacejka magic-formula coefficients of the front axle
  tire_front:
    # stiffness factor; default 10.0
    B: 10.0
    # shape factor; default 1.4
    C: 1.4
    # peak factor (peak lateral force / normal load at mu = 1); default 1.5
    D: 1.5
    # curvature factor (<= 1); default 0.3
    E: 0.3
  # Pacejka magic-formula coefficients of the rear axle
  tire_rear:
    # stiffness factor; default 11.0
    B: 11.0
    # shape factor; default 1.4
    C: 1.4
    # peak factor (peak lateral force / normal load at mu = 1); default 1.55
    D: 1.55
    # curvature factor (<= 1); default 0.3
    E: 0.3
  # road friction relative to the tyre data (wet ~ 0.6); default 1.0
  friction_scale: 1.0
  # air density [kg/m^3]; default 1.2
  air_density_kgpm3: 1.2
  # drag coefficient times frontal area, Cd*A [m^2]; default 1.2
  drag_area_m2: 1.2
  # lift coefficient times area, Cl*A [m^2]; default 2.5
  downforce_area_m2: 2.5
  # share of the downforce on the front axle [0..1]; default 0.45
  aero_balance_front: 0.45
  # rolling resistance coefficient (times normal load); default 0.015
  rolling_resistance: 0.015
  # steering angle limit at the wheels [rad]; default 0.6
  max_steer_rad: 0.6
  # steering actuator: full lock to full lock [s]; default 0.4
  lock_to_lock_time_s: 0.4
  # first-order lag of the steering column [s]; default 0.04
  steer_time_constant_s: 0.04
  # maximum drive force at the contact patches, all motors [N]; default 2600.0
  max_drive_force_N: 2600.0
  # maximum braking force of the motors [N]; default 1800.0
  max_recuperation_force_N: 1800.0
  # maximum hydraulic brake force (and EBS) [N]; default 4500.0
  max_brake_force_N: 4500.0
  # drivetrain power limit [W]; default 80000.0
  max_power_W: 80000.0
  # motor/brake force response, first-order lag [s]; default 0.03
  force_time_constant_s: 0.03

# sensor extrinsics in the vehicle frame (ISO 8855: x forward, y left, z up)

estimation:
  # process noise of the rigid-body model (GNSS or GSS present)
  rigid_body_noise:
    # position X, Y white-noise density [m^2/s]; default 2e-05
    position_m2ps: 2e-05
    # heading [rad^2/s]; default 2e-06
    yaw_rad2ps: 2e-06
    # velocity vx, vy [m^2/s^3]; default 0.001
    velocity_m2ps3: 0.001
    # yaw rate (random walk) [rad^2/s^3]; default 20.0
    yaw_rate_rad2ps3: 20.0
    # acceleration (jerk random walk) [m^2/s^5]; default 2000.0
    accel_m2ps5: 2000.0
  # process noise of the kinematic fallback (GNSS and GSS lost)
  kinematic_noise:
    # position X, Y white-noise density [m^2/s]; default 2e-05
    position_m2ps: 2e-05
    # heading [rad^2/s]; default 2e-06
    yaw_rad2ps: 2e-06
    # velocity vx, vy [m^2/s^3]; default 0.05
    velocity_m2ps3: 0.05
    # yaw rate (random walk) [rad^2/s^3]; default 0.5
    yaw_rate_rad2ps3: 0.5
    # acceleration (jerk random walk) [m^2/s^5]; default 20.0
    accel_m2ps5: 20.0
  # chi-square gate probability per sensor (1 disables the gate)
  gate_probability:
    # gnss_position gate probability (0..1]; default 0.999
    gnss_position: 0.999
    # gnss_heading gate probability (0..1]; default 0.999
    gnss_heading: 0.999
    # gnss_velocity gate probability (0..1]; default 0.999
    gnss_velocity: 0.999
    # imu_accel gate probability (0..1]; default 0.999
    imu_accel: 0.999
    # imu_yaw_rate gate probability (0..1]; default 0.999
    imu_yaw_rate: 0.999
    # gss gate probability (0..1]; default 0.999
    gss: 0.999
    # steering gate probability (0..1]; default 0.999
    steering: 0.999
  # a sensor counts as available while its last accepted sample is at most this old [s]
  timeout_s:
    # gnss_position timeout [s]; default 0.3
    gnss_position: 0.3
    # gnss_heading timeout [s]; default 0.3
    gnss_heading: 0.3
    # gnss_velocity timeout [s]; default 0.3
    gnss_velocity: 0.3
    # imu_accel timeout [s]; default 0.05
    imu_accel: 0.05
    # imu_yaw_rate timeout [s]; default 0.05
    imu_yaw_rate: 0.05
    # gss timeout [s]; default 0.1
    gss: 0.1
    # steering timeout [s]; default 0.2
    steering: 0.2
  # late samples up to this age are fused in time order [s]; default 0.5
  oosm_horizon_s: 0.5
  # samples kept for re-processing (>= horizon x total sensor rate); default 1024
  history_capacity: 1024
  # longer predictions are split into sub-steps [s]; default 0.01
  max_predict_step_s: 0.01
  # a sample further ahead of the filter time is rejected [s]; default 10.0
  max_time_gap_s: 10.0
  # GSS position x [m] (must equal sensors.gss.position.x_m); default -0.6
  gss_x_m: -0.6
  # GSS position y [m] (must equal sensors.gss.position.y_m); default 0.0
  gss_y_m: 0.0
  # GSS constant while the IMU integrates this much: stuck [m/s]; default 2.0
  gss_stuck_delta_v_mps: 2.0
  # GSS changes smaller than this count as constant [m/s]; default 1e-09
  gss_stuck_tolerance_mps: 1e-09
  # heading change beyond yaw rate x dt + this is a jump [rad]; default 0.2
  heading_jump_rad: 0.2
  # GNSS rejected this long with nothing accepted: reset to it [s] (0 = never); default 1.0
  gnss_reset_after_s: 1.0
  # CG to rear axle for the kinematic fallback [m] (must equal vehicle.lr_m); default 0.73
  lr_m: 0.73
  # wheelbase for the kinematic fallback [m] (must equal vehicle.lf_m + lr_m); default 1.53
  wheelbase_m: 1.53
  # time constant pulling vy, r onto the kinematic values [s]; default 0.05
  kinematic_relaxation_s: 0.05
  # the kinematic fallback predicts only below this speed [m/s]; default 10.0
  kinematic_max_speed_mps: 10.0
  # heading std at a GNSS initialisation [rad]; default 3.0
  init_yaw_std_rad: 3.0
  # vx, vy std at a GNSS initialisation [m/s]; default 2.0
  init_speed_std_mps: 2.0
  # yaw-rate std at initialisation [rad/s]; default 0.5
  init_yaw_rate_std_radps: 0.5
  # acceleration std at initialisation [m/s^2]; default 2.0
  init_accel_std_mps2: 2.0
  # position std of initialize(pose) [m]; default 0.05
  init_pose_position_std_m: 0.05
  # heading std of initialize(pose) [rad]; default 0.02
  init_pose_yaw_std_rad: 0.02
  # speed std of initialize(pose) (car on the line) [m/s]; default 0.05
  init_pose_speed_std_mps: 0.05

# FastSLAM (fsd::slam::FastSlamOptions)

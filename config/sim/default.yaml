# fsd-sim configuration (fsd-sim --config FILE): every key with its value (docs/sim.md).
# A missing key keeps the built-in default; unknown keys, wrong types and
# impossible values are errors.

# vehicle parameters (fsd::VehicleParams, as fsd-car's vehicle section)
vehicle:
  # mass with driver kit and autonomous system [kg]
  mass_kg: 230.0
  # yaw moment of inertia [kg m^2]
  yaw_inertia_kgm2: 110.0
  # CG to front axle [m]
  lf_m: 0.8
  # CG to rear axle [m]
  lr_m: 0.73
  # track width [m]
  track_width_m: 1.22
  # front axle to front wing [m] (footprint for cone hits)
  front_overhang_m: 0.55
  # rear axle to the rear of the car [m]
  rear_overhang_m: 0.45
  # overall width [m]
  overall_width_m: 1.45
  # gravitational acceleration [m/s^2]
  gravity_mps2: 9.81
  # Pacejka magic-formula coefficients of the front axle
  tire_front:
    # stiffness factor
    B: 10.0
    # shape factor
    C: 1.4
    # peak factor (peak lateral force / normal load at mu = 1)
    D: 1.5
    # curvature factor (<= 1)
    E: 0.3
  # Pacejka magic-formula coefficients of the rear axle
  tire_rear:
    # stiffness factor
    B: 11.0
    # shape factor
    C: 1.4
    # peak factor (peak lateral force / normal load at mu = 1)
    D: 1.55
    # curvature factor (<= 1)
    E: 0.3
  # road friction relative to the tyre data (wet ~ 0.6)
  friction_scale: 1.0
  # air density [kg/m^3]
  air_density_kgpm3: 1.2
  # drag coefficient times frontal area, Cd*A [m^2]
  drag_area_m2: 1.2
  # lift coefficient times area, Cl*A [m^2]
  downforce_area_m2: 2.5
  # share of the downforce on the front axle [0..1]
  aero_balance_front: 0.45
  # rolling resistance coefficient (times normal load)
  rolling_resistance: 0.015
  # steering angle limit at the wheels [rad]
  max_steer_rad: 0.6
  # steering actuator: full lock to full lock [s]
  lock_to_lock_time_s: 0.4
  # first-order lag of the steering column [s]
  steer_time_constant_s: 0.04
  # maximum drive force at the contact patches, all motors [N]
  max_drive_force_N: 2600.0
  # maximum braking force of the motors [N]
  max_recuperation_force_N: 1800.0
  # maximum hydraulic brake force (and EBS) [N]
  max_brake_force_N: 4500.0
  # drivetrain power limit [W]
  max_power_W: 80000.0
  # motor/brake force response, first-order lag [s]
  force_time_constant_s: 0.03

# simulated vehicle sensors (fsd::sim)
sensors:
  # dual-antenna RTK GNSS (GnssSimOptions)
  gnss:
    # when samples are taken and arrive
    schedule:
      # sample rate [Hz]
      rate_hz: 20.0
      # sample time to arrival at the stack [s]
      latency_s: 0.02
      # time of the first sample (phase between sensors) [s]
      first_sample_s: 0.0
      # no reading for sample times inside these windows: [[start_s, end_s], ...] [s]
      outages: []
    # position noise with RTK, per ENU axis [m]
    position_sigma_m: 0.02
    # dual-antenna heading noise [rad]
    yaw_sigma_rad: 0.003490658503988659
    # velocity noise per ENU axis [m/s]
    velocity_sigma_mps: 0.03
    # position noise without RTK corrections [m]
    degraded_position_sigma_m: 0.5
    # heading noise without RTK corrections [rad]
    degraded_yaw_sigma_rad: 0.017453292519943295
    # velocity noise without RTK corrections [m/s]
    degraded_velocity_sigma_mps: 0.1
    # fixes inside these windows lack RTK: [[start_s, end_s], ...] [s]
    degraded: []
  # IMU (ImuSimOptions)
  imu:
    # when samples are taken and arrive
    schedule:
      # sample rate [Hz]
      rate_hz: 200.0
      # sample time to arrival at the stack [s]
      latency_s: 0.002
      # time of the first sample (phase between sensors) [s]
      first_sample_s: 0.0
      # no reading for sample times inside these windows: [[start_s, end_s], ...] [s]
      outages: []
    # acceleration white noise per axis [m/s^2]
    accel_sigma_mps2: 0.1
    # yaw-rate white noise [rad/s]
    yaw_rate_sigma_radps: 0.005
    # constant acceleration bias [x, y], vehicle frame [m/s^2]
    accel_bias_mps2: [0.0, 0.0]
    # constant yaw-rate bias [rad/s]
    yaw_rate_bias_radps: 0.0
  # optical ground-speed sensor (GssSimOptions)
  gss:
    # when samples are taken and arrive
    schedule:
      # sample rate [Hz]
      rate_hz: 100.0
      # sample time to arrival at the stack [s]
      latency_s: 0.01
      # time of the first sample (phase between sensors) [s]
      first_sample_s: 0.0
      # no reading for sample times inside these windows: [[start_s, end_s], ...] [s]
      outages: []
    # mounting point [x, y] in the vehicle frame [m]
    lever_arm_m: [-0.6, 0.0]
    # velocity white noise per axis [m/s]
    velocity_sigma_mps: 0.02

# statistical cone detector (ConeDetectorSimOptions)
detector:
  # when samples are taken and arrive
  schedule:
    # sample rate [Hz]
    rate_hz: 20.0
    # sample time to arrival at the stack [s]
    latency_s: 0.05
    # time of the first sample (phase between sensors) [s]
    first_sample_s: 0.0
    # no reading for sample times inside these windows: [[start_s, end_s], ...] [s]
    outages: []
  # the two overlapping mono cameras (125 deg together)
  near_camera:
    # the camera detects cones
    enabled: true
    # camera position [x, y] in the vehicle frame [m]
    mount_m: [0.0, 0.0]
    # optical axis relative to vehicle x [rad]
    heading_rad: 0.0
    # horizontal field of view, (0, 2 pi] [rad]
    fov_rad: 2.1816615649929116
    # closer cones are not detected [m]
    min_range_m: 0.5
    # farther cones are not detected [m]
    max_range_m: 12.0
    # radial noise sigma at ref_range_m [m]
    range_sigma_ref_m: 0.15
    # reference range of the radial noise [m]
    ref_range_m: 10.0
    # radial sigma grows with (range / ref_range_m)^this, [0, 8]
    range_sigma_exponent: 2.0
    # floor of the radial sigma [m]
    range_sigma_min_m: 0.02
    # tangential sigma = range x this [rad]
    bearing_sigma_rad: 0.005235987755982988
    # a visible cone is not reported, per sighting [0..1]
    miss_probability: 0.05
  # the far-range stereo camera
  stereo_camera:
    # the camera detects cones
    enabled: true
    # camera position [x, y] in the vehicle frame [m]
    mount_m: [0.0, 0.0]
    # optical axis relative to vehicle x [rad]
    heading_rad: 0.0
    # horizontal field of view, (0, 2 pi] [rad]
    fov_rad: 0.7853981633974483
    # closer cones are not detected [m]
    min_range_m: 2.0
    # farther cones are not detected [m]
    max_range_m: 30.0
    # radial noise sigma at ref_range_m [m]
    range_sigma_ref_m: 0.4
    # reference range of the radial noise [m]
    ref_range_m: 20.0
    # radial sigma grows with (range / ref_range_m)^this, [0, 8]
    range_sigma_exponent: 2.0
    # floor of the radial sigma [m]
    range_sigma_min_m: 0.03
    # tangential sigma = range x this [rad]
    bearing_sigma_rad: 0.002617993877991494
    # a visible cone is not reported, per sighting [0..1]
    miss_probability: 0.05
  # a detection's colour is reported unknown [0..1]
  color_unknown_probability: 0.05
  # a detection is reported as another known colour [0..1]
  color_confusion_probability: 0.02
  # blue is reported yellow and vice versa [0..1]
  color_swap_probability: 0.0
  # false cones per frame, Poisson mean, [0, 100]
  false_positive_mean_per_frame: 0.1
  # at most this many false cones per frame, <= 1000
  max_false_positives_per_frame: 8
  # cones behind nearer cones are hidden
  occlusion: false

# the stack's module options: fsd-car's keys of these groups
stack:
  # the mission
  mission:
    # AS state machine timing (rules)
    state_machine:
      # time in AS Ready before Go is accepted [s]
      ready_min_s: 5.0
      # no motion for this long after entering AS Driving [s]
      driving_hold_s: 3.0
  # vehicle state EKF (fsd::estimation::VehicleEkfOptions)
  estimation:
    # process noise of the rigid-body model (GNSS or GSS present)
    rigid_body_noise:
      # position X, Y white-noise density [m^2/s]
      position_m2ps: 2e-05
      # heading [rad^2/s]
      yaw_rad2ps: 2e-06
      # velocity vx, vy [m^2/s^3]
      velocity_m2ps3: 0.001
      # yaw rate (random walk) [rad^2/s^3]
      yaw_rate_rad2ps3: 20.0
      # acceleration (jerk random walk) [m^2/s^5]
      accel_m2ps5: 2000.0
    # process noise of the kinematic fallback (GNSS and GSS lost)
    kinematic_noise:
      # position X, Y white-noise density [m^2/s]
      position_m2ps: 2e-05
      # heading [rad^2/s]
      yaw_rad2ps: 2e-06
      # velocity vx, vy [m^2/s^3]
      velocity_m2ps3: 0.05
      # yaw rate (random walk) [rad^2/s^3]
      yaw_rate_rad2ps3: 0.5
      # acceleration (jerk random walk) [m^2/s^5]
      accel_m2ps5: 20.0
    # chi-square gate probability per sensor (1 disables the gate)
    gate_probability:
      # gnss_position gate probability (0..1]
      gnss_position: 0.999
      # gnss_heading gate probability (0..1]
      gnss_heading: 0.999
      # gnss_velocity gate probability (0..1]
      gnss_velocity: 0.999
      # imu_accel gate probability (0..1]
      imu_accel: 0.999
      # imu_yaw_rate gate probability (0..1]
      imu_yaw_rate: 0.999
      # gss gate probability (0..1]
      gss: 0.999
      # steering gate probability (0..1]
      steering: 0.999
    # a sensor counts as available while its last accepted sample is at most this old [s]
    timeout_s:
      # gnss_position timeout [s]
      gnss_position: 0.3
      # gnss_heading timeout [s]
      gnss_heading: 0.3
      # gnss_velocity timeout [s]
      gnss_velocity: 0.3
      # imu_accel timeout [s]
      imu_accel: 0.05
      # imu_yaw_rate timeout [s]
      imu_yaw_rate: 0.05
      # gss timeout [s]
      gss: 0.1
      # steering timeout [s]
      steering: 0.2
    # late samples up to this age are fused in time order [s]
    oosm_horizon_s: 0.5
    # samples kept for re-processing (>= horizon x total sensor rate)
    history_capacity: 1024
    # longer predictions are split into sub-steps [s]
    max_predict_step_s: 0.01
    # a sample further ahead of the filter time is rejected [s]
    max_time_gap_s: 10.0
    # GSS position x [m] (must equal sensors.gss.position.x_m)
    gss_x_m: -0.6
    # GSS position y [m] (must equal sensors.gss.position.y_m)
    gss_y_m: 0.0
    # GSS constant while the IMU integrates this much: stuck [m/s]
    gss_stuck_delta_v_mps: 2.0
    # GSS changes smaller than this count as constant [m/s]
    gss_stuck_tolerance_mps: 1e-09
    # heading change beyond yaw rate x dt + this is a jump [rad]
    heading_jump_rad: 0.2
    # GNSS rejected this long with nothing accepted: reset to it [s] (0 = never)
    gnss_reset_after_s: 1.0
    # CG to rear axle for the kinematic fallback [m] (must equal vehicle.lr_m)
    lr_m: 0.73
    # wheelbase for the kinematic fallback [m] (must equal vehicle.lf_m + lr_m)
    wheelbase_m: 1.53
    # time constant pulling vy, r onto the kinematic values [s]
    kinematic_relaxation_s: 0.05
    # the kinematic fallback predicts only below this speed [m/s]
    kinematic_max_speed_mps: 10.0
    # heading std at a GNSS initialisation [rad]
    init_yaw_std_rad: 3.0
    # vx, vy std at a GNSS initialisation [m/s]
    init_speed_std_mps: 2.0
    # yaw-rate std at initialisation [rad/s]
    init_yaw_rate_std_radps: 0.5
    # acceleration std at initialisation [m/s^2]
    init_accel_std_mps2: 2.0
    # position std of initialize(pose) [m]
    init_pose_position_std_m: 0.05
    # heading std of initialize(pose) [rad]
    init_pose_yaw_std_rad: 0.02
    # speed std of initialize(pose) (car on the line) [m/s]
    init_pose_speed_std_mps: 0.05
  # FastSLAM (fsd::slam::FastSlamOptions)
  slam:
    # number of particles N
    particles: 60
    # prediction: position random walk per axis at standstill [m/sqrt(s)]
    position_noise_m_per_sqrt_s: 0.005
    # added per m/s of speed [m/sqrt(s) per m/s]
    position_noise_per_speed_per_sqrt_s: 0.002
    # prediction: heading random walk at zero yaw rate [rad/sqrt(s)]
    yaw_noise_rad_per_sqrt_s: 0.002
    # added per rad/s of yaw rate [rad/sqrt(s) per rad/s]
    yaw_noise_per_yaw_rate_per_sqrt_s: 0.005
    # only cones this close to the car are association candidates [m]
    association_radius_m: 20.0
    # Euclidean gate around an observation [m]
    gate_distance_m: 1.5
    # Mahalanobis gate (chi-square, 2 dof; 9.21 = 99 %)
    gate_chi2: 9.21
    # sample_most_likely (paper: random among the most likely) or maximum_likelihood
    association: sample_most_likely
    # 'most likely': squared distance within this of the best
    ambiguity_chi2: 1.0
    # floor added to observation/landmark variances [m^2]
    min_variance_m2: 1e-04
    # observations less certain than this are ignored [m]
    max_observation_sigma_m: 2.0
    # sensor region for the not-observed weights: minimum range [m]
    sensor_min_range_m: 1.0
    # sensor region: maximum range [m]
    sensor_max_range_m: 10.0
    # sensor region: full field of view [rad]
    sensor_fov_rad: 1.9198621771937625
    # farther observations are dropped [m]
    observation_max_range_m: 15.0
    # weight: cone in sensor range not observed
    w_no: 0.6
    # weight: matched cone predicted outside the sensor range
    w_or: 0.2
    # weight: new cone inserted
    w_nc: 0.05
    # delete cones seen in fewer than min_quality of their chances
    delete_low_quality: true
    # n_seen / (n_seen + n_not_seen) below this deletes a cone [0..1]
    min_quality: 0.5
    # two cones both likely for one observation and this close are merged [m]
    merge_distance_m: 0.45
    # landmark covariance floor [m]
    landmark_min_sigma_m: 0.0
    # resample when n_eff < this x N [0..1]
    resample_threshold: 0.5
    # share of particles re-spread after resampling [0..1]
    exploration_fraction: 0.2
    # re-spread position sigma [m]
    exploration_position_sigma_m: 0.01
    # re-spread heading sigma [rad]
    exploration_yaw_sigma_rad: 0.001
    # localisation: detect a kidnapped pose and search globally
    detect_kidnap: false
    # kidnap alarm when fewer observations than this fraction match [0..1]
    kidnap_match_fraction: 0.3
    # ... for this many consecutive updates
    kidnap_updates: 2
    # updates with fewer observations do not count
    kidnap_min_observations: 4
    # global search radius around the current estimate [m]
    relocalise_radius_m: 12.0
    # prior maps: how far a cone may stand off the handbook line/circle [m]
    prior_cone_sigma_m: 0.05
    # acceleration prior: lane-width random walk [m/sqrt(s)]
    lane_width_noise_m_per_sqrt_s: 0.01
    # farther from every prior line/circle: treated as a new cone [m]
    prior_outlier_distance_m: 1.0
    # random seed (deterministic runs)
    seed: 1
    # shared-map grid cell [m] (>= 2 x gate_distance_m)
    cell_size_m: 4.0
  # path planning (fsd::planning)
  planning:
    # centerline from the cone map (gate-tree search + spline)
    centerline:
      # gate-tree search
      search:
        # gates costed around each node [m]
        search_radius_m: 8.0
        # cheapest gates kept per node (1..4)
        branching: 3
        # tree depth (1..4)
        depth: 3
        # gates closer than this to a node are ignored [m]
        min_step_m: 1.0
        # narrower cone pairs are no gate [m]
        min_gate_width_m: 2.6
        # wider cone pairs are no gate [m]
        max_gate_width_m: 6.5
        # width with zero width cost [m]
        nominal_gate_width_m: 3.5
        # sharper turns are rejected [rad]
        max_heading_change_rad: 1.3962634015954636
        # more oblique passages are rejected [rad]
        max_passage_angle_rad: 1.2217304763960306
        # steps leaving a gate more obliquely are rejected [rad] (pi/2: off)
        max_departure_angle_rad: 1.0471975511965976
        # cost per metre to the previous gate
        weight_distance: 0.3
        # cost per m^2 of width deviation
        weight_width: 1.0
        # cost per rad^2 of heading change
        weight_heading: 6.0
        # cost per rad^2 of passage angle
        weight_passage: 5.0
        # colour cost: blue left, yellow right
        color_correct_cost: 0.0
        # colour cost: an orange cone with a correct or orange partner
        color_orange_cost: 0.2
        # colour cost: a cone of unknown colour
        color_uncertain_cost: 1.0
        # colour cost: both cones the same colour, or one on the wrong side
        color_same_cost: 8.0
        # colour cost: yellow left and blue right
        color_inverted_cost: 30.0
        # cost per cone inside the lane piece between two gates
        weight_cone_in_lane: 3.0
        # cost per cone within step_clearance_m of a step between gates
        weight_cone_near_step: 9.0
        # a step this close to a cone would touch it [m]
        step_clearance_m: 0.7
        # cones closer than this are neighbours in one boundary row; a step crossing them is rejected [m] (0: off)
        boundary_edge_m: 1.9
        # two same-colour cones closer than this are neighbours in one row too [m] (0: off)
        same_color_row_edge_m: 2.0
        # a gate of two same-colour cones at most this wide is a boundary edge [m] (0: off)
        same_color_edge_m: 3.0
        # cost per boundary edge crossed (above max_gate_cost: rejected)
        weight_boundary_crossing: 25.0
        # costlier gates are rejected (ends the path)
        max_gate_cost: 20.0
        # cost per unfilled tree level of a dead end with cones ahead (stopped inside the view)
        dead_end_level_cost: 17.0
        # cost per unfilled tree level of a dead end at the edge of the view (no cone ahead)
        view_end_level_cost: 15.0
        # a gate this close to the start closes the loop [m]
        close_radius_m: 2.0
        # the loop may close only after this path length [m]
        min_loop_length_m: 40.0
        # reaching one of the first N gates also closes the loop
        closing_gates: 3
        # shorter results are reported as too short
        min_path_gates: 3
        # the search stops after this many gates
        max_path_gates: 1000
        # with no gate path, follow the one visible boundary (its colour, or colour-blind a row of close cones, gives the side)
        one_boundary_fallback: false
        # the one-boundary fallback
        one_boundary:
          # the path runs this far inside the row [m]
          offset_m: 1.5
          # the row starts at a cone this close to the car [m]
          first_cone_radius_m: 8.0
          # farther cones are not the row's next cone [m]
          max_spacing_m: 5.5
          # sharper bends end the row [rad]
          max_turn_rad: 1.0471975511965976
          # the row's first step may turn this far from the car's heading [rad]
          first_step_max_turn_rad: 2.0943951023931953
          # a path point closer than this to any cone ends the path [m]
          min_clearance_m: 1.0
          # shorter rows give no path
          min_cones: 2
          # the row stops after this many cones
          max_cones: 12
          # a tight row's cones stand closer than this: it overrides a gate path that crosses it, and it is the colour-blind fallback (<= min_gate_width_m; 0: off) [m]
          tight_row_spacing_m: 2.6
          # shorter chains are no tight row
          tight_row_min_cones: 3
  # MPC (fsd::control::MpcOptions)
  control:
    # stages H
    horizon: 40
    # stage length [s]
    dt_s: 0.05
    # RK4 steps per stage for the vehicle model
    rk4_substeps: 1
    # weight per m^2 of squared distance to the centerline
    q_contour: 4.0
    # reward per m/s of speed
    q_speed: 0.2
    # reward per m of progress
    q_progress: 1.0
    # weight per (rad/s)^2 of steering rate
    q_steer_rate: 0.5
    # weight per kN^2 of force change per stage
    q_force_rate: 2.0
    # weight per squared slack
    q_slack: 1000.0
    # exact-penalty weight per unit of slack
    q_slack_linear: 200.0
    # damping per (rad/s)^2 of yaw rate
    q_yaw_rate: 0.05
    # |lateral offset| <= this + slack [m]
    lane_half_width_m: 0.35
    # friction-ellipse radius as a fraction of the grip
    grip_margin: 0.92
    # speed limit [m/s]
    max_speed_mps: 30.0
    # steering bound of the plan from stage 2, fraction of the lock
    planned_steer_fraction: 0.95
    # upper bound of the progress per stage [m]
    max_progress_step_m: 2.0
    # force rate limit [kN/s]
    max_force_rate_kNps: 40.0
    # kinematic/dynamic model blend
    blend:
      # pure kinematic model below this speed [m/s]
      kinematic_below_mps: 3.0
      # pure dynamic model above this speed [m/s]
      dynamic_above_mps: 6.0
    # kinematic model: relaxation of vy, r [s]
    kinematic_relaxation_s: 0.05
    # SQP iterations per control step (RTI: 1)
    sqp_iterations: 1
    # SQP iterations of the first solve, from the initial guess
    cold_start_sqp_iterations: 30
    # stop when the step is this small (scaled units)
    sqp_tolerance: 1e-06
    # interior-point iterations per QP
    qp_max_iterations: 40
    # interior point: complementarity and residual tolerance
    qp_tolerance: 1e-05
    # Hessian regularisation
    regularisation: 1e-06
  # the MPC in the racing laps (fsd::mission::RacingMpcOptions)
  racing:
    # cold start after this long at a standstill without progress (0: never) [s]
    restart_after_s: 1.0
    # a standstill for the cold start [m/s]
    restart_below_mps: 0.2
    # braking at the end: the speed limit this far below the speed [m/s]
    stop_speed_margin_mps: 1.0
    # lane row from the map's cones (false: control.lane_half_width_m)
    lane_from_cones: false
    # the lane from the cones (fsd::planning::RaceLaneOptions)
    lane:
      # base radius of a boundary cone [m]
      cone_radius_m: 0.114
      # kept between the car's side and a cone's base [m]
      margin_m: 0.25
      # farthest a boundary is searched from the centerline [m]
      max_half_width_m: 10.0
      # offset step of the clearance scan [m]
      search_step_m: 0.05

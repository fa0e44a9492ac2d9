control:
  # stages H; default 40
  horizon: 40
  # stage length [s]; default 0.05
  dt_s: 0.05
  # RK4 steps per stage for the vehicle model; default 1
  rk4_substeps: 1
  # weight per m^2 of squared distance to the centerline; default 4.0
  q_contour: 4.0
  # reward per m/s of speed; default 0.2
  q_speed: 0.2
  # reward per m of progress; default 1.0
  q_progress: 1.0
  # weight per (rad/s)^2 of steering rate; default 0.5
  q_steer_rate: 0.5
  # weight per kN^2 of force change per stage; default 2.0
  q_force_rate: 2.0
  # weight per squared slack; default 1000.0
  q_slack: 1000.0
  # exact-penalty weight per unit of slack; default 200.0
  q_slack_linear: 200.0
  # damping per (rad/s)^2 of yaw rate; default 0.05
  q_yaw_rate: 0.05
  # |lateral offset| <= this + slack [m]; default 0.35
  lane_half_width_m: 0.35
  # friction-ellipse radius as a fraction of the grip; default 0.92
  grip_margin: 0.92
  # speed limit [m/s]; default 30.0
  max_speed_mps: 30.0
  # steering bound of the plan from stage 2, fraction of the lock; default 0.95
  planned_steer_fraction: 0.95
  # upper bound of the progress per stage [m]; default 2.0
  max_progress_step_m: 2.0
  # force rate limit [kN/s]; default 40.0
  max_force_rate_kNps: 40.0
  # kinematic/dynamic model blend
  blend:
    # pure kinematic model below this speed [m/s]; default 3.0
    kinematic_below_mps: 3.0
    # pure dynamic model above this speed [m/s]; default 6.0
    dynamic_above_mps: 6.0
  # kinematic model: relaxation of vy, r [s]; default 0.05
  kinematic_relaxation_s: 0.05
  # SQP iterations per control step (RTI: 1); default 1
  sqp_iterations: 1
  # SQP iterations of the first solve, from the initial guess; default 30
  cold_start_sqp_iterations: 30
  # stop when the step is this small (scaled units); default 1e-06
  sqp_tolerance: 1e-06
  # interior-point iterations per QP; default 40
  qp_max_iterations: 40
  # interior point: complementarity and residual tolerance; default 1e-05
  qp_tolerance: 1e-05
  # Hessian regularisation; default 1e-06
  regularisation: 1e-06

# emergency brake system supervision (fsd::ebs)

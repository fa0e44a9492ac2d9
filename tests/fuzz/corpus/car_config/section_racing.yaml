racing:
  # cold start after this long at a standstill without progress (0: never) [s]; default 1.0
  restart_after_s: 1.0
  # a standstill for the cold start [m/s]; default 0.2
  restart_below_mps: 0.2
  # braking at the end: the speed limit this far below the speed [m/s]; default 1.0
  stop_speed_margin_mps: 1.0
  # lane row from the map's cones (false: control.lane_half_width_m); default false
  lane_from_cones: false
  # the lane from the cones (fsd::planning::RaceLaneOptions)
  lane:
    # base radius of a boundary cone [m]; default 0.114
    cone_radius_m: 0.114
    # kept between the car's side and a cone's base [m]; default 0.25
    margin_m: 0.25
    # farthest a boundary is searched from the centerline [m]; default 10.0
    max_half_width_m: 10.0
    # offset step of the clearance scan [m]; default 0.05
    search_step_m: 0.05

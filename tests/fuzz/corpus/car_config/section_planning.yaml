planning:
  # centerline from the cone map (gate-tree search + spline)
  centerline:
    # gate-tree search
    search:
      # gates costed around each node [m]; default 8.0
      search_radius_m: 8.0
      # cheapest gates kept per node (1..4); default 3
      branching: 3
      # tree depth (1..4); default 3
      depth: 3
      # gates closer than this to a node are ignored [m]; default 1.0
      min_step_m: 1.0
      # narrower cone pairs are no gate [m]; default 2.6
      min_gate_width_m: 2.6
      # wider cone pairs are no gate [m]; default 6.5
      max_gate_width_m: 6.5
      # width with zero width cost [m]; default 3.5
      nominal_gate_width_m: 3.5
      # sharper turns are rejected [rad]; default 1.3962634015954636
      max_heading_change_rad: 1.3962634015954636
      # more oblique passages are rejected [rad]; default 1.2217304763960306
      max_passage_angle_rad: 1.2217304763960306
      # steps leaving a gate more obliquely are rejected [rad] (pi/2: off); default 1.0471975511965976
      max_departure_angle_rad: 1.0471975511965976
      # cost per metre to the previous gate; default 0.3
      weight_distance: 0.3
      # cost per m^2 of width deviation; default 1.0
      weight_width: 1.0
      # cost per rad^2 of heading change; default 6.0
      weight_heading: 6.0
      # cost per rad^2 of passage angle; default 5.0
      weight_passage: 5.0
      # colour cost: blue left, yellow right; default 0.0
      color_correct_cost: 0.0
      # colour cost: an orange cone with a correct or orange partner; default 0.2
      color_orange_cost: 0.2
      # colour cost: a cone of unknown colour; default 1.0
      color_uncertain_cost: 1.0
      # colour cost: both cones the same colour, or one on the wrong side; default 8.0
      color_same_cost: 8.0
      # colour cost: yellow left and blue right; default 30.0
      color_inverted_cost: 30.0
      # cost per cone inside the lane piece between two gates; default 3.0
      weight_cone_in_lane: 3.0
      # cost per cone within step_clearance_m of a step between gates; default 9.0
      weight_cone_near_step: 9.0
      # a step this close to a cone would touch it [m]; default 0.7
      step_clearance_m: 0.7
      # cones closer than this are neighbours in one boundary row; a step crossing them is rejected [m] (0: off); default 1.9
      boundary_edge_m: 1.9
      # two same-colour cones closer than this are neighbours in one row too [m] (0: off); default 2.0
      same_color_row_edge_m: 2.0
      # a gate of two same-colour cones at most this wide is a boundary edge [m] (0: off); default 3.0
      same_color_edge_m: 3.0
      # cost per boundary edge crossed (above max_gate_cost: rejected); default 25.0
      weight_boundary_crossing: 25.0
      # costlier gates are rejected (ends the path); default 20.0
      max_gate_cost: 20.0
      # cost per unfilled tree level of a dead end with cones ahead (stopped inside the view); default 17.0
      dead_end_level_cost: 17.0
      # cost per unfilled tree level of a dead end at the edge of the view (no cone ahead); default 15.0
      view_end_level_cost: 15.0
      # a gate this close to the start closes the loop [m]; default 2.0
      close_radius_m: 2.0
      # the loop may close only after this path length [m]; default 40.0
      min_loop_length_m: 40.0
      # reaching one of the first N gates also closes the loop; default 3
      closing_gates: 3
      # shorter results are reported as too short; default 3
      min_path_gates: 3
      # the search stops after this many gates; default 1000
      max_path_gates: 1000
      # with no gate path, follow the one visible boundary (its colour, or colour-blind a row of close cones, gives the side); default false
      one_boundary_fallback: false
      # the one-boundary fallback
      one_boundary:
        # the path runs this far inside the row [m]; default 1.5
        offset_m: 1.5
        # the row starts at a cone this close to the car [m]; default 8.0
        first_cone_radius_m: 8.0
        # farther cones are not the row's next cone [m]; default 5.5
        max_spacing_m: 5.5
        # sharper bends end the row [rad]; default 1.0471975511965976
        max_turn_rad: 1.0471975511965976
        # the row's first step may turn this far from the car's heading [rad]; default 2.0943951023931953
        first_step_max_turn_rad: 2.0943951023931953
        # a path point closer than this to any cone ends the path [m]; default 1.0
        min_clearance_m: 1.0
        # shorter rows give no path; default 2
        min_cones: 2
        # the row stops after this many cones; default 12
        max_cones: 12
        # a tight row's cones stand closer than this: it overrides a gate path that crosses it, and it is the colour-blind fallback (<= min_gate_width_m; 0: off) [m]; default 2.6
        tight_row_spacing_m: 2.6
        # shorter chains are no tight row; default 3
        tight_row_min_cones: 3
    # centerline point spacing [m]; default 4.0
    spacing_m: 4.0
    # arc-length refits of the spline (0..10); default 2
    spline_reparam_iterations: 2
    # start pose: track (given), infer (from the big orange cones) or automatic {track, infer, automatic}; default automatic
    start: automatic
  # what the planner sees of the map
  local_view:
    # cones farther than this are not seen [m]; default 20.0
    range_m: 20.0
    # full field of view, centred on the heading [rad]; default 2.1816615649929116
    fov_rad: 2.1816615649929116
    # drop every colour (all unknown); default false
    colour_blind: false
  # acceleration path (FS rules layout)
  acceleration:
    # start line to finish line [m]; default 75.0
    length_m: 75.0
    # the car starts this far behind the start line [m]; default 0.3
    start_offset_m: 0.3
    # exit (braking) lane after the finish line [m]; default 100.0
    braking_length_m: 100.0
    # centerline point spacing [m]; default 4.0
    spacing_m: 4.0
    # start-line centre and driving direction
    origin:
      # start line x in the map [m]; default 0.0
      x: 0.0
      # start line y in the map [m]; default 0.0
      y: 0.0
      # start line direction in the map [rad]; default 0.0
      yaw: 0.0
  # skidpad path (FS rules layout)
  skidpad:
    # distance between the circle centres [m]; default 18.25
    circle_distance_m: 18.25
    # inner circle diameter [m]; default 15.25
    inner_diameter_m: 15.25
    # outer circle diameter [m]; default 21.25
    outer_diameter_m: 21.25
    # entry lane before the crossing point [m]; default 15.0
    entry_length_m: 15.0
    # exit lane after the crossing point [m]; default 20.0
    exit_length_m: 20.0
    # laps of each circle; default 2
    laps_per_side: 2
    # point spacing [m] (adjusted to divide a lap); default 4.0
    spacing_m: 4.0
    # crossing point and entry direction
    origin:
      # crossing point x in the map [m]; default 0.0
      x: 0.0
      # crossing point y in the map [m]; default 0.0
      y: 0.0
      # crossing point direction in the map [rad]; default 0.0
      yaw: 0.0
  # progress along a mission path
  sequencer:
    # projection searched within +- this of the last progress [m]; default 8.0
    window_m: 8.0

# MPC (fsd::control::MpcOptions)

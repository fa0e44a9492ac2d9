perception:
  # cone detector: colour (classical segmentation) or centernet (ONNX network) {colour, centernet}; default colour
  detector: colour
  # detector centernet: ONNX model file (relative to this file); default ""
  centernet_model: ""
  # keypoint sigma the cone fitter assumes (centernet: ~4 at 960x600) [px]; default 2.0
  keypoint_sigma_px: 2.0
  # frames of several cameras captured within this are one cone frame, deduplicated [s]; default 0.005
  camera_sync_s: 0.005
  # cone frame reaches the stack at capture + this; < 0: + the measured processing time (live) [s]; default -1.0
  processing_latency_s: -1.0
  # colour-segmentation detector (HSV hue ranges 0..180)
  colour_detector:
    # blue hue range
    blue:
      # blue hue from; default 100
      lo: 100
      # blue hue to; default 130
      hi: 130
    # yellow hue range
    yellow:
      # yellow hue from; default 20
      lo: 20
      # yellow hue to; default 35
      hi: 35
    # orange hue range
    orange:
      # orange hue from; default 3
      lo: 3
      # orange hue to; default 17
      hi: 17
    # minimum saturation (0..255); default 130
    min_saturation: 130
    # minimum value/brightness (0..255); default 120
    min_value: 120
    # smallest colour blob [px]; default 6
    min_part_area_px: 6
    # smallest cone [px]; default 8
    min_cone_height_px: 8
    # max vertical gap between parts, relative to the taller part; default 1.0
    max_gap_rel: 1.0
    # cones touching the image border by this are dropped [px]; default 1
    border_margin_px: 1
  # CenterNet network detector
  centernet:
    # network input width [px]; default 512
    input_width: 512
    # network input height [px]; default 320
    input_height: 320
    # pixel scaling before the network; default 0.00392156862745098
    scale: 0.00392156862745098
    # BGR image -> RGB network input; default false
    swap_rb: false
    # network outputs: heatmap, size, offset[, keypoints]; default ["heatmap", "size", "offset", "keypoints"]
    output_names: ["heatmap", "size", "offset", "keypoints"]
    # heatmap decoding
    decoder:
      # minimum centre score [0..1]; default 0.4
      score_threshold: 0.4
      # at most this many detections per image; default 100
      max_detections: 100
      # input pixels per output pixel; default 4.0
      stride: 4.0
      # apply a sigmoid to the heatmap first; default false
      heatmap_is_logit: false
      # cone colour of each heatmap channel; default [blue, yellow, orange_small, orange_big, unknown]
      class_colours: [blue, yellow, orange_small, orange_big, unknown]
  # RANSAC ground plane from the depth cloud
  ground_plane:
    # RANSAC hypotheses; default 100
    max_iterations: 100
    # point-to-plane distance of an inlier [m]; default 0.03
    inlier_threshold_m: 0.03
    # fewer inliers than this fraction: no plane (0..1]; default 0.3
    min_inlier_fraction: 0.3
    # fewer finite points: error; default 50
    min_points: 50
    # hypotheses are scored on this many random points; default 4096
    score_sample_size: 4096
    # least-squares refits; default 2
    refine_iterations: 2
    # expected up direction in the cloud's frame [x, y, z] (zeros: no prior); default [0.0, 0.0, 0.0]
    prior_normal: [0.0, 0.0, 0.0]
    # allowed deviation from prior_normal [rad]; default 0.5
    max_tilt_rad: 0.5
    # RANSAC sampling seed; default 1
    seed: 1
  # depth of a detection by clustering its box's depths
  depth_cluster:
    # box pixels are subsampled to at most this many; default 1024
    max_samples: 1024
    # sorted depths further apart than gap_abs_m + gap_rel x depth split [m]; default 0.15
    gap_abs_m: 0.15
    # relative part of the split gap; default 0.03
    gap_rel: 0.03
    # nearest valid depth to the midpoint within this [px]; default 3
    midpoint_search_radius_px: 3
    # smallest cluster; default 3
    min_cluster_size: 3
    # with a ground-aligned camera: samples below this height are ground [m]; default 0.04
    min_height_m: 0.04
  # Ceres cone pose fit from keypoints and depth
  cone_fitter:
    # lambda1: (1 / relative depth sigma)^2; default 2500.0
    depth_weight: 2500.0
    # lambda2: (1 / relative height sigma)^2; default 40000.0
    ground_weight: 40000.0
    # depth-only mode: bearing sigma as a fraction of box height; default 0.15
    box_center_sigma: 0.15
    # solver iterations; default 50
    max_iterations: 50
    # depths and fits closer than this are rejected [m]; default 0.5
    min_depth_m: 0.5
    # depths and fits farther than this are rejected [m]; default 80.0
    max_depth_m: 80.0
  # merging the cameras' detections of one cone
  dedup:
    # chi-square gate, 2 dof (9.21 = 99 %); default 9.21
    gate_chi2: 9.21
    # a blue and a yellow cone are never merged; default true
    require_same_colour: true
    # one camera never sees the same cone twice; default true
    across_cameras_only: true

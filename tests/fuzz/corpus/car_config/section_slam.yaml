slam:
  # number of particles N; default 60
  particles: 60
  # prediction: position random walk per axis at standstill [m/sqrt(s)]; default 0.005
  position_noise_m_per_sqrt_s: 0.005
  # added per m/s of speed [m/sqrt(s) per m/s]; default 0.002
  position_noise_per_speed_per_sqrt_s: 0.002
  # prediction: heading random walk at zero yaw rate [rad/sqrt(s)]; default 0.002
  yaw_noise_rad_per_sqrt_s: 0.002
  # added per rad/s of yaw rate [rad/sqrt(s) per rad/s]; default 0.005
  yaw_noise_per_yaw_rate_per_sqrt_s: 0.005
  # only cones this close to the car are association candidates [m]; default 20.0
  association_radius_m: 20.0
  # Euclidean gate around an observation [m]; default 1.5
  gate_distance_m: 1.5
  # Mahalanobis gate (chi-square, 2 dof; 9.21 = 99 %); default 9.21
  gate_chi2: 9.21
  # sample_most_likely (paper: random among the most likely) or maximum_likelihood {sample_most_likely, maximum_likelihood}; default sample_most_likely
  association: sample_most_likely
  # 'most likely': squared distance within this of the best; default 1.0
  ambiguity_chi2: 1.0
  # floor added to observation/landmark variances [m^2]; default 1e-04
  min_variance_m2: 1e-04
  # observations less certain than this are ignored [m]; default 2.0
  max_observation_sigma_m: 2.0
  # sensor region for the not-observed weights: minimum range [m]; default 1.0
  sensor_min_range_m: 1.0
  # sensor region: maximum range [m]; default 10.0
  sensor_max_range_m: 10.0
  # sensor region: full field of view [rad]; default 1.9198621771937625
  sensor_fov_rad: 1.9198621771937625
  # farther observations are dropped [m]; default 15.0
  observation_max_range_m: 15.0
  # weight: cone in sensor range not observed; default 0.6
  w_no: 0.6
  # weight: matched cone predicted outside the sensor range; default 0.2
  w_or: 0.2
  # weight: new cone inserted; default 0.05
  w_nc: 0.05
  # delete cones seen in fewer than min_quality of their chances; default true
  delete_low_quality: true
  # n_seen / (n_seen + n_not_seen) below this deletes a cone [0..1]; default 0.5
  min_quality: 0.5
  # two cones both likely for one observation and this close are merged [m]; default 0.45
  merge_distance_m: 0.45
  # landmark covariance floor [m]; default 0.0
  landmark_min_sigma_m: 0.0
  # resample when n_eff < this x N [0..1]; default 0.5
  resample_threshold: 0.5
  # share of particles re-spread after resampling [0..1]; default 0.2
  exploration_fraction: 0.2
  # re-spread position sigma [m]; default 0.01
  exploration_position_sigma_m: 0.01
  # re-spread heading sigma [rad]; default 0.001
  exploration_yaw_sigma_rad: 0.001
  # localisation: detect a kidnapped pose and search globally; default false
  detect_kidnap: false
  # kidnap alarm when fewer observations than this fraction match [0..1]; default 0.3
  kidnap_match_fraction: 0.3
  # ... for this many consecutive updates; default 2
  kidnap_updates: 2
  # updates with fewer observations do not count; default 4
  kidnap_min_observations: 4
  # global search radius around the current estimate [m]; default 12.0
  relocalise_radius_m: 12.0
  # prior maps: how far a cone may stand off the handbook line/circle [m]; default 0.05
  prior_cone_sigma_m: 0.05
  # acceleration prior: lane-width random walk [m/sqrt(s)]; default 0.01
  lane_width_noise_m_per_sqrt_s: 0.01
  # farther from every prior line/circle: treated as a new cone [m]; default 1.0
  prior_outlier_distance_m: 1.0
  # random seed (deterministic runs); default 1
  seed: 1
  # shared-map grid cell [m] (>= 2 x gate_distance_m); default 4.0
  cell_size_m: 4.0

# path planning (fsd::planning)

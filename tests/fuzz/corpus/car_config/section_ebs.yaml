ebs:
  # EBS check-up sequence before AS Ready
  checkup:
    # tank pressure sensor
    tank_sensor:
      # tank sensor: pressure at 4.5 V [bar]; default 16.0
      full_scale_bar: 16.0
      # output noise standard deviation [bar]; default 0.08
      noise_bar: 0.08
      # reading of a healthy sensor when the EBS is ready [bar]; default 10.0
      nominal_bar: 10.0
      # output at 0 bar [V]; default 0.5
      zero_V: 0.5
      # output change from 0 bar to full scale [V]; default 4.0
      span_V: 4.0
      # below: open circuit / short to ground [V]; default 0.4
      valid_min_V: 0.4
      # above: short to supply [V]; default 4.6
      valid_max_V: 4.6
    # regulated line pressure sensor
    line_sensor:
      # line sensor: pressure at 4.5 V [bar]; default 10.0
      full_scale_bar: 10.0
      # output noise standard deviation [bar]; default 0.05
      noise_bar: 0.05
      # reading of a healthy sensor when the EBS is ready [bar]; default 6.0
      nominal_bar: 6.0
      # output at 0 bar [V]; default 0.5
      zero_V: 0.5
      # output change from 0 bar to full scale [V]; default 4.0
      span_V: 4.0
      # below: open circuit / short to ground [V]; default 0.4
      valid_min_V: 0.4
      # above: short to supply [V]; default 4.6
      valid_max_V: 4.6
    # hydraulic brake pressure sensor
    brake_sensor:
      # brake sensor: pressure at 4.5 V [bar]; default 160.0
      full_scale_bar: 160.0
      # output noise standard deviation [bar]; default 0.8
      noise_bar: 0.8
      # reading of a healthy sensor when the EBS is ready [bar]; default 66.0
      nominal_bar: 66.0
      # output at 0 bar [V]; default 0.5
      zero_V: 0.5
      # output change from 0 bar to full scale [V]; default 4.0
      span_V: 4.0
      # below: open circuit / short to ground [V]; default 0.4
      valid_min_V: 0.4
      # above: short to supply [V]; default 4.6
      valid_max_V: 4.6
    # the tank-side pneumatic sensor is fitted; default true
    tank_sensor_fitted: true
    # expected step period [s]; default 0.001
    period_s: 0.001
    # a continuous condition must fail this long [s]; default 0.02
    debounce_s: 0.02
    # manual mode: 'no pressure' below this [bar]; default 0.3
    pressure_free_bar: 0.3
    # manual mode: pressure-free this long ... [s]; default 0.5
    vent_hold_s: 0.5
    # ... within this time [s]; default 2.0
    vent_timeout_s: 2.0
    # minimum tank pressure [bar]; default 8.0
    tank_min_bar: 8.0
    # maximum tank pressure [bar]; default 11.0
    tank_max_bar: 11.0
    # minimum regulated line pressure [bar]; default 5.6
    line_min_bar: 5.6
    # maximum regulated line pressure [bar]; default 6.4
    line_max_bar: 6.4
    # line may not read more than tank + this [bar]; default 0.5
    line_over_tank_tol_bar: 0.5
    # brake pressure while released at most [bar]; default 5.0
    brake_released_max_bar: 5.0
    # each circuit must reach this when applied [bar]; default 55.0
    brake_applied_min_bar: 55.0
    # pressures in band this long ... [s]; default 0.3
    pressurise_hold_s: 0.3
    # ... within this time [s]; default 1.0
    pressurise_timeout_s: 1.0
    # leak test duration [s]; default 2.0
    leak_test_s: 2.0
    # maximum fitted pressure drop over the leak test [bar/s]; default 0.05
    max_drop_rate_barps: 0.05
    # valve command to brake_applied_min_bar at most [s]; default 0.15
    build_timeout_s: 0.15
    # front-only / rear-only hold [s]; default 0.3
    hold_s: 0.3
    # both-circuit hold [s]; default 0.6
    both_hold_s: 0.6
    # the line must dip this much when the cylinder fills [bar]; default 0.8
    min_line_dip_bar: 0.8
    # line back in band at least this long before the hold ends [s]; default 0.05
    recover_margin_s: 0.05
    # brakes released within this time [s]; default 0.3
    release_timeout_s: 0.3
  # EBS monitor while driving
  monitor:
    # tank pressure sensor
    tank_sensor:
      # tank sensor: pressure at 4.5 V [bar]; default 16.0
      full_scale_bar: 16.0
      # output noise standard deviation [bar]; default 0.08
      noise_bar: 0.08
      # reading of a healthy sensor when the EBS is ready [bar]; default 10.0
      nominal_bar: 10.0
      # output at 0 bar [V]; default 0.5
      zero_V: 0.5
      # output change from 0 bar to full scale [V]; default 4.0
      span_V: 4.0
      # below: open circuit / short to ground [V]; default 0.4
      valid_min_V: 0.4
      # above: short to supply [V]; default 4.6
      valid_max_V: 4.6
    # regulated line pressure sensor
    line_sensor:
      # line sensor: pressure at 4.5 V [bar]; default 10.0
      full_scale_bar: 10.0
      # output noise standard deviation [bar]; default 0.05
      noise_bar: 0.05
      # reading of a healthy sensor when the EBS is ready [bar]; default 6.0
      nominal_bar: 6.0
      # output at 0 bar [V]; default 0.5
      zero_V: 0.5
      # output change from 0 bar to full scale [V]; default 4.0
      span_V: 4.0
      # below: open circuit / short to ground [V]; default 0.4
      valid_min_V: 0.4
      # above: short to supply [V]; default 4.6
      valid_max_V: 4.6
    # hydraulic brake pressure sensor
    brake_sensor:
      # brake sensor: pressure at 4.5 V [bar]; default 160.0
      full_scale_bar: 160.0
      # output noise standard deviation [bar]; default 0.8
      noise_bar: 0.8
      # reading of a healthy sensor when the EBS is ready [bar]; default 66.0
      nominal_bar: 66.0
      # output at 0 bar [V]; default 0.5
      zero_V: 0.5
      # output change from 0 bar to full scale [V]; default 4.0
      span_V: 4.0
      # below: open circuit / short to ground [V]; default 0.4
      valid_min_V: 0.4
      # above: short to supply [V]; default 4.6
      valid_max_V: 4.6
    # the tank-side pneumatic sensor is fitted; default true
    tank_sensor_fitted: true
    # minimum tank pressure (one full stop in reserve) [bar]; default 7.0
    tank_min_bar: 7.0
    # maximum tank pressure [bar]; default 11.0
    tank_max_bar: 11.0
    # minimum line pressure [bar]; default 5.6
    line_min_bar: 5.6
    # maximum line pressure [bar]; default 6.4
    line_max_bar: 6.4
    # line may not read more than tank + this [bar]; default 0.5
    line_over_tank_tol_bar: 0.5
    # EBS brake pressure while it should be held off [bar]; default 5.0
    brake_released_max_bar: 5.0
    # a violation must last this long [s]; default 0.05
    debounce_s: 0.05
    # longer gaps between sensor samples trigger [s]; default 0.02
    max_sample_gap_s: 0.02

# cone perception (fsd::perception, fsd::vision)

estimation:
  gate_probability: [.nan, .inf, -.inf, 0.99, 1e400]
vehicle:
  mass_kg: -0.0

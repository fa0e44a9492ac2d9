base: &b {x_m: 1.0, y_m: 0.0, z_m: 0.3}
sensors:
  gss:
    position: *b

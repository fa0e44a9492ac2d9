can: {dbc: fsd.dbc, dbc_options: {lenient: true}}
mission:
  kind: skidpad
  laps: 4

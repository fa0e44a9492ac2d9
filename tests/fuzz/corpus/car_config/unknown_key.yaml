slam:
  partcles: 100

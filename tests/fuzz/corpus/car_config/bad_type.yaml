control:
  horizon: abc

can:
  # SocketCAN interface of the car's bus (used when log is empty); default "can0"
  interface: "can0"
  # candump log to replay instead of the bus (relative to this file); empty = live bus; default ""
  log: ""
  # the car's DBC file (relative to this file); default "data/can/fsd.dbc"
  dbc: "../data/can/fsd.dbc"
  # SocketCAN socket options
  socketcan:
    # enable CAN FD frames (CAN_RAW_FD_FRAMES); default true
    fd_frames: true
    # receive the frames this socket sends (CAN_RAW_RECV_OWN_MSGS); default false
    receive_own: false
  # replaying a candump log
  replay:
    # keep the log's timing (false: as fast as possible); default true
    original_timing: true
    # time-lapse factor with original timing (2 = twice as fast); default 1.0
    speed: 1.0

# cameras: a list; each with its frame source, intrinsics and mount

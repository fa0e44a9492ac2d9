cameras:
  - # camera 0
    # camera name (unique; used in logs); default "camera"
    name: "left"
    # where the frames come from
    source:
      # device (V4L2 or GStreamer), video (file) or images (directory with timestamps.csv) {device, video, images}; default device
      type: device
      # device path/index, video file or image directory (files relative to this file); default ""
      path: "/dev/video0"
      # device: GStreamer pipeline ending in appsink (overrides path); empty = V4L2; default ""
      pipeline: ""
      # device: requested image width [px], 0 = the camera's; default 0
      width: 0
      # device: requested image height [px], 0 = the camera's; default 0
      height: 0
      # device: requested rate; video: time-stamp rate (0 = the file's); images: rate without timestamps.csv [Hz]; default 0.0
      frame_rate_hz: 30.0
      # video/images: time stamp of the first frame [s]; default 0.0
      start_time_s: 0.0
    # pinhole intrinsics and OpenCV distortion (k1, k2, k3 radial; p1, p2 tangential)
    intrinsics:
      # focal length x [px]; default 1000.0
      fx: 1371.0
      # focal length y [px]; default 1000.0
      fy: 1371.0
      # principal point x [px]; default 960.0
      cx: 960.0
      # principal point y [px]; default 600.0
      cy: 600.0
      # radial distortion k1; default 0.0
      k1: -0.05
      # radial distortion k2; default 0.0
      k2: 0.01
      # radial distortion k3; default 0.0
      k3: 0.0
      # tangential distortion p1; default 0.0
      p1: 0.0
      # tangential distortion p2; default 0.0
      p2: 0.0
      # image width [px]; default 1920
      width: 1920
      # image height [px]; default 1200
      height: 1200
    # camera pose in the vehicle frame
    mount:
      # entry pupil position
      position:
        # camera: x (forward) in the vehicle frame [m]; default 0.5
        x_m: 0.5
        # camera: y (left) [m]; default 0.0
        y_m: 0.0
        # camera: z (up, above the ground) [m]; default 1.0
        z_m: 1.0
      # optical axis left of vehicle x [rad]; default 0.0
      yaw_rad: 0.48
      # optical axis below the horizontal [rad]; default 0.0
      pitch_down_rad: 0.02
      # roll about the optical axis [rad]; default 0.0
      roll_rad: 0.0
  - # camera 1
    # camera name (unique; used in logs); default "camera"
    name: "right"
    # where the frames come from
    source:
      # device (V4L2 or GStreamer), video (file) or images (directory with timestamps.csv) {device, video, images}; default device
      type: device
      # device path/index, video file or image directory (files relative to this file); default ""
      path: "/dev/video1"
      # device: GStreamer pipeline ending in appsink (overrides path); empty = V4L2; default ""
      pipeline: ""
      # device: requested image width [px], 0 = the camera's; default 0
      width: 0
      # device: requested image height [px], 0 = the camera's; default 0
      height: 0
      # device: requested rate; video: time-stamp rate (0 = the file's); images: rate without timestamps.csv [Hz]; default 0.0
      frame_rate_hz: 30.0
      # video/images: time stamp of the first frame [s]; default 0.0
      start_time_s: 0.0
    # pinhole intrinsics and OpenCV distortion (k1, k2, k3 radial; p1, p2 tangential)
    intrinsics:
      # focal length x [px]; default 1000.0
      fx: 1371.0
      # focal length y [px]; default 1000.0
      fy: 1371.0
      # principal point x [px]; default 960.0
      cx: 960.0
      # principal point y [px]; default 600.0
      cy: 600.0
      # radial distortion k1; default 0.0
      k1: -0.05
      # radial distortion k2; default 0.0
      k2: 0.01
      # radial distortion k3; default 0.0
      k3: 0.0
      # tangential distortion p1; default 0.0
      p1: 0.0
      # tangential distortion p2; default 0.0
      p2: 0.0
      # image width [px]; default 1920
      width: 1920
      # image height [px]; default 1200
      height: 1200
    # camera pose in the vehicle frame
    mount:
      # entry pupil position
      position:
        # camera: x (forward) in the vehicle frame [m]; default 0.5
        x_m: 0.5
        # camera: y (left) [m]; default 0.0
        y_m: 0.0
        # camera: z (up, above the ground) [m]; default 1.0
        z_m: 1.0
      # optical axis left of vehicle x [rad]; default 0.0
      yaw_rad: -0.48
      # optical axis below the horizontal [rad]; default 0.0
      pitch_down_rad: 0.02
      # roll about the optical axis [rad]; default 0.0
      roll_rad: 0.0

# the mission

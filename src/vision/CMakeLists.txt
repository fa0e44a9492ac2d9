# SPDX-License-Identifier: MIT
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d dnn)
find_package(Threads REQUIRED)  # LiveFrameSource's capture thread
fsd_add_module(vision
  SOURCES synthetic_camera.cpp colour_detector.cpp centernet_detector.cpp pnp_baseline.cpp
          frame_source.cpp live_frame_source.cpp
  DEPS fsd::perception ${OpenCV_LIBS} Threads::Threads
  FIND_DEPENDENCIES "OpenCV COMPONENTS core imgproc imgcodecs videoio calib3d dnn" "Threads")
target_include_directories(fsd_vision SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

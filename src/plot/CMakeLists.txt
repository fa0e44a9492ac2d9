# SPDX-License-Identifier: MIT
# PNG figures in world metres with OpenCV: fsd-sim's report, fsd-track plot, the tests'
# failure figures.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
fsd_add_module(plot
  SOURCES canvas.cpp
  DEPS fsd::core opencv_core opencv_imgproc opencv_imgcodecs
  FIND_DEPENDENCIES "OpenCV COMPONENTS core imgproc imgcodecs")
target_include_directories(fsd_plot SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

# Helpers shared by the apps (not part of the installed library): PNG plotting
# with OpenCV, a small JSON writer and argument parsing.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(fsd_app_common STATIC canvas.cpp)
target_include_directories(fsd_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsd_app_common PUBLIC fsd::core opencv_core opencv_imgproc opencv_imgcodecs)
fsd_warnings(fsd_app_common PRIVATE)

# Helpers shared by the apps (not part of the installed library): PNG plotting
# with OpenCV, a small JSON writer and argument parsing.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(fsd_app_common STATIC canvas.cpp)
target_include_directories(fsd_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsd_app_common PUBLIC fsd::core opencv_core opencv_imgproc opencv_imgcodecs)
fsd_warnings(fsd_app_common PRIVATE)

# The car's CAN <-> stack mapping and main loop (fsd-car, fsd-sim --record): one place
# for the DBC signals the stack consumes and sends.
if(TARGET fsd_can AND TARGET fsd_mission AND TARGET fsd_estimation)
  add_library(fsd_car_io STATIC car_can_io.cpp car_loop.cpp)
  target_include_directories(fsd_car_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fsd_car_io PUBLIC fsd::can fsd::mission fsd::estimation fsd::slam fsd::planning fsd::control)
  target_compile_definitions(fsd_car_io PRIVATE FSD_DEFAULT_DBC="${PROJECT_SOURCE_DIR}/data/can/fsd.dbc")
  fsd_warnings(fsd_car_io PRIVATE)
endif()
# The car's cameras: frame sources -> detector -> ConeFitter -> dedup -> cone frames.
if(TARGET fsd_car_io AND TARGET fsd_vision AND TARGET fsd_perception)
  # perception_worker: CarCameras on its own thread (fsd-car --run with live cameras).
  find_package(Threads REQUIRED)
  add_library(fsd_car_camera STATIC car_camera.cpp perception_worker.cpp)
  target_link_libraries(fsd_car_camera PUBLIC fsd_car_io fsd::vision fsd::perception Threads::Threads)
  fsd_warnings(fsd_car_camera PRIVATE)
endif()

# The car: CAN I/O over the car's DBC, the loop that steps the stack, the cameras'
# perception (on the loop's thread or a worker's), cone-frame logs and recordings.
find_package(Threads REQUIRED)
fsd_add_module(car
  SOURCES can_io.cpp car_loop.cpp cameras.cpp perception_worker.cpp
  DEPS fsd::can fsd::mission fsd::vision fsd::perception Threads::Threads
  PRIVATE_DEPS fsd::io
  FIND_DEPENDENCIES "Threads")

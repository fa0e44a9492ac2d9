# Consumes an installed fsd exactly as another team would. Built and run by
# tests/package/run.sh against a fresh install prefix.
cmake_minimum_required(VERSION 3.25)
project(fsd_package_test LANGUAGES CXX)
find_package(fsd 0.1 CONFIG REQUIRED COMPONENTS core models io)
add_executable(package_test main.cpp)
target_link_libraries(package_test PRIVATE fsd::io fsd::models)
add_executable(umbrella_test umbrella.cpp)
target_link_libraries(umbrella_test PRIVATE fsd::fsd)

# The apps' JSON writer (until the apps write JSON with nlohmann-json): header only.
add_library(fsd_app_common INTERFACE)
target_include_directories(fsd_app_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

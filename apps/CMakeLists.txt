# Thin command-line apps; each lives in apps/<name>/ with its own CMakeLists.txt.
# Shared app helpers first (plotting), then every apps/<name>/.
add_subdirectory(common)
file(GLOB _fsd_app_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
# An app is skipped when the module it is built on was not built.
set(_fsd_app_module_fsd-track planning)
set(_fsd_app_module_fsd-sim estimation)
set(_fsd_app_module_fsd-ebs ebs)
set(_fsd_app_module_fsd-can can)
set(_fsd_app_module_fsd-car mission)
foreach(dir IN LISTS _fsd_app_dirs)
  get_filename_component(_app ${dir} NAME)
  set(_needs ${_fsd_app_module_${_app}})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT _app STREQUAL "common"
     AND (NOT _needs OR TARGET fsd_${_needs}))
    add_subdirectory(${dir})
  endif()
endforeach()

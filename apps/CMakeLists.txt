# Thin command-line apps; each lives in apps/<name>/ with its own CMakeLists.txt.
# Shared app helpers first (plotting), then every apps/<name>/.
add_subdirectory(common)
file(GLOB _fsd_app_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS _fsd_app_dirs)
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt AND NOT dir MATCHES "/common$")
    add_subdirectory(${dir})
  endif()
endforeach()

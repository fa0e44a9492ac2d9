# Install rules and the fsdConfig.cmake package (also exported from the build tree).
include_guard(GLOBAL)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/fsd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(FSD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fsd)
get_property(FSD_BUILT_MODULES GLOBAL PROPERTY FSD_BUILT_MODULES)
get_property(FSD_FIND_DEPENDENCIES GLOBAL PROPERTY FSD_FIND_DEPENDENCIES)
list(REMOVE_DUPLICATES FSD_FIND_DEPENDENCIES)
set(FSD_FIND_DEPENDENCY_CALLS "")
foreach(dep IN LISTS FSD_FIND_DEPENDENCIES)
  string(REPLACE "|" " " dep "${dep}")
  string(APPEND FSD_FIND_DEPENDENCY_CALLS "find_dependency(${dep})\n")
endforeach()

install(EXPORT fsdTargets NAMESPACE fsd:: DESTINATION ${FSD_INSTALL_CMAKEDIR})
export(EXPORT fsdTargets NAMESPACE fsd:: FILE ${PROJECT_BINARY_DIR}/fsdTargets.cmake)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fsdConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fsdConfig.cmake INSTALL_DESTINATION ${FSD_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fsdConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fsdConfig.cmake ${PROJECT_BINARY_DIR}/fsdConfigVersion.cmake
        DESTINATION ${FSD_INSTALL_CMAKEDIR})

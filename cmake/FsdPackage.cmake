# SPDX-License-Identifier: MIT
# Install rules and the fsdConfig.cmake package (also exported from the build tree).
# Each module has its own export set (fsd_<m>Targets.cmake); fsdTargets.cmake holds the
# umbrella fsd::fsd. fsdConfig.cmake loads only the requested components, the modules
# they depend on and those modules' packages (FSD_COMPONENT_TABLE below).
include_guard(GLOBAL)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/fsd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${FSD_GENERATED_INCLUDE_DIR}/fsd/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fsd)

set(FSD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fsd)
get_property(FSD_BUILT_MODULES GLOBAL PROPERTY FSD_BUILT_MODULES)

set(FSD_COMPONENT_TABLE "")
foreach(m IN LISTS FSD_BUILT_MODULES)
  get_property(deps GLOBAL PROPERTY FSD_MODULE_DEPS_${m})
  get_property(finds GLOBAL PROPERTY FSD_MODULE_FINDS_${m})
  foreach(dep IN LISTS deps)
    if(NOT dep IN_LIST FSD_BUILT_MODULES)
      message(FATAL_ERROR "fsd module '${m}' depends on fsd::${dep}, which is not built")
    endif()
  endforeach()
  string(APPEND FSD_COMPONENT_TABLE
         "set(_fsd_modules_of_${m} \"${deps}\")\nset(_fsd_packages_of_${m} \"${finds}\")\n")
  install(EXPORT fsd_${m}Targets NAMESPACE fsd:: DESTINATION ${FSD_INSTALL_CMAKEDIR})
  export(EXPORT fsd_${m}Targets NAMESPACE fsd:: FILE ${PROJECT_BINARY_DIR}/fsd_${m}Targets.cmake)
endforeach()

install(EXPORT fsdTargets NAMESPACE fsd:: DESTINATION ${FSD_INSTALL_CMAKEDIR})
export(EXPORT fsdTargets NAMESPACE fsd:: FILE ${PROJECT_BINARY_DIR}/fsdTargets.cmake)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fsdConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fsdConfig.cmake INSTALL_DESTINATION ${FSD_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fsdConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
# The config finds libyaml with the find module shipped beside it (build tree too).
configure_file(${PROJECT_SOURCE_DIR}/cmake/FindLibYAML.cmake ${PROJECT_BINARY_DIR}/FindLibYAML.cmake COPYONLY)
install(FILES ${PROJECT_BINARY_DIR}/fsdConfig.cmake ${PROJECT_BINARY_DIR}/fsdConfigVersion.cmake
        ${PROJECT_SOURCE_DIR}/cmake/FindLibYAML.cmake DESTINATION ${FSD_INSTALL_CMAKEDIR})

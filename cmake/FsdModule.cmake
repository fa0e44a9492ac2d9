# SPDX-License-Identifier: MIT
# fsd_add_module(<name> [HEADER_ONLY] [SOURCES ...] [DEPS ...] [PRIVATE_DEPS ...]
#                [FIND_DEPENDENCIES "<find_dependency args>;..."])
#
# Creates target fsd_<name> with alias fsd::<name> and export name <name>, installs it
# in its own export set fsd_<name>Targets, records it as a built component, and
# remembers what the installed config needs for it: the fsd modules among DEPS and
# PRIVATE_DEPS, and the find_dependency() calls of FIND_DEPENDENCIES (one string per
# call, arguments separated by spaces or "|"). A consumer that asks for some components
# gets those modules, the modules they depend on, and only their packages.
include_guard(GLOBAL)

function(fsd_warnings target scope)
  target_compile_options(${target} ${scope} -Wall -Wextra -Wpedantic)
  if(FSD_WARNINGS_AS_ERRORS)
    target_compile_options(${target} ${scope} -Werror)
  endif()
endfunction()

function(fsd_add_module name)
  cmake_parse_arguments(ARG "HEADER_ONLY" "" "SOURCES;DEPS;PRIVATE_DEPS;FIND_DEPENDENCIES" ${ARGN})
  set(target fsd_${name})
  if(ARG_HEADER_ONLY)
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${FSD_GENERATED_INCLUDE_DIR}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
    target_compile_features(${target} INTERFACE cxx_std_20)
  else()
    add_library(${target} ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${FSD_GENERATED_INCLUDE_DIR}>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    target_compile_features(${target} PUBLIC cxx_std_20)
    set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    fsd_warnings(${target} PRIVATE)
  endif()
  add_library(fsd::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT fsd_${name}Targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set_property(GLOBAL APPEND PROPERTY FSD_BUILT_MODULES ${name})
  set(modules "")
  foreach(dep IN LISTS ARG_DEPS ARG_PRIVATE_DEPS)
    if(dep MATCHES "^fsd::(.+)$")
      list(APPEND modules ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY FSD_MODULE_DEPS_${name} "${modules}")
  set(finds "")
  foreach(dep IN LISTS ARG_FIND_DEPENDENCIES)
    string(REPLACE " " "|" dep "${dep}")
    list(APPEND finds "${dep}")
  endforeach()
  set_property(GLOBAL PROPERTY FSD_MODULE_FINDS_${name} "${finds}")
endfunction()

# fsd_add_test_suite(<module> [PER_FILE] [LIBS ...]): gtest binary fsd_<module>_tests
# from tests/<module>/*_test.cpp, or with PER_FILE one binary per test file
# (fsd_<module>_<file>), for modules whose tests are large or developed in parallel.
function(fsd_add_test_suite module)
  cmake_parse_arguments(ARG "PER_FILE" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tests/${module}/*_test.cpp")
  if(NOT sources)
    return()
  endif()
  if(ARG_PER_FILE)
    foreach(src IN LISTS sources)
      get_filename_component(stem ${src} NAME_WE)
      _fsd_test_binary(fsd_${module}_${stem} ${module} "${src}" "${ARG_LIBS}")
    endforeach()
  else()
    _fsd_test_binary(fsd_${module}_tests ${module} "${sources}" "${ARG_LIBS}")
  endif()
endfunction()

function(_fsd_test_binary exe module sources libs)
  add_executable(${exe} ${sources})
  target_link_libraries(${exe} PRIVATE fsd::${module} ${libs} fsd_test_support
                        GTest::gtest GTest::gmock GTest::gtest_main)
  fsd_warnings(${exe} PRIVATE)
  gtest_discover_tests(${exe} DISCOVERY_MODE PRE_TEST
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "FSD_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endfunction()

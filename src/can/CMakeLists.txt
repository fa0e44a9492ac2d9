# SPDX-License-Identifier: MIT
# CAN: DBC parser and codec, candump logs, replay, transports. Linux only (SocketCAN).
find_package(Threads REQUIRED)
fsd_add_module(can
  SOURCES dbc_lexer.cpp dbc_parser.cpp text_encoding.cpp codec.cpp candump.cpp replay.cpp
          loopback.cpp socketcan.cpp
  DEPS fsd::core Threads::Threads
  FIND_DEPENDENCIES "Threads")
target_include_directories(fsd_can PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# GCC 12 at -O3 reports a false -Wrestrict on `"text" + std::string` (GCC bug 105329),
# which the parsers' error messages use throughout.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(fsd_can PRIVATE -Wno-restrict)
endif()

# SPDX-License-Identifier: MIT
find_package(Threads REQUIRED)
fsd_add_module(ebs
  SOURCES fault.cpp pneumatic_circuit.cpp checkup.cpp monitor.cpp scenario.cpp campaign.cpp
  DEPS fsd::core Threads::Threads
  FIND_DEPENDENCIES "Threads")

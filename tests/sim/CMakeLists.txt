# SPDX-License-Identifier: MIT
fsd_add_test_suite(sim PER_FILE LIBS fsd::io)
# Closed-loop tests simulate minutes of driving: always build them optimised
# (Eigen at -O0 is ~30x slower), debug info stays on.
if(TARGET fsd_sim_runner_test)
  target_compile_options(fsd_sim_runner_test PRIVATE -O2)
endif()

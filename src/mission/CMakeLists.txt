# SPDX-License-Identifier: MIT
# AutonomousSystem wires the whole stack: estimation, SLAM, planning and control. Its parts
# are header-only; the orchestrator itself is compiled once.
fsd_add_module(mission SOURCES autonomous_system.cpp
               DEPS fsd::core fsd::estimation fsd::slam fsd::planning fsd::control)

# AutonomousSystem wires the whole stack: estimation, SLAM, planning and control.
fsd_add_module(mission HEADER_ONLY DEPS fsd::core fsd::estimation fsd::slam fsd::planning fsd::control)

fsd_add_module(mission HEADER_ONLY DEPS fsd::core)

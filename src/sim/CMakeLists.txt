# SPDX-License-Identifier: MIT
fsd_add_module(sim HEADER_ONLY DEPS fsd::models)

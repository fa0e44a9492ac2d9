# SPDX-License-Identifier: MIT
fsd_add_module(planning HEADER_ONLY DEPS fsd::core fsd::models)

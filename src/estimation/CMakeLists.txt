# SPDX-License-Identifier: MIT
fsd_add_module(estimation HEADER_ONLY DEPS fsd::models)

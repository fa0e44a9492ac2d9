# SPDX-License-Identifier: MIT
fsd_add_module(slam HEADER_ONLY DEPS fsd::core)

# SPDX-License-Identifier: MIT
fsd_add_module(models HEADER_ONLY DEPS fsd::core)

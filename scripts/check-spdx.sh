#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# CI check: every tracked source file carries its SPDX licence line (scripts/add-spdx.sh
# adds it). Exit 1 with the list of files that lack it.
set -euo pipefail
exec "$(dirname "${BASH_SOURCE[0]}")/add-spdx.sh" --check

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The project's main job, run by `./scripts/fsd run`: the closed-loop simulator
# on its built-in default (Trackdrive, 10 laps, FSG19 layout, driven by the full
# stack; ~10-15 s wall on a shared 2-core machine). Extra arguments go to fsd-sim
# (see `fsd-sim --help`, e.g. `--driver oracle`); the report goes to $FSD_OUT
# (default out/).
set -euo pipefail
BUILD="$1"; shift
OUT="${FSD_OUT:-out}"
"$BUILD/apps/fsd-sim/fsd-sim" --out "$OUT" "$@"

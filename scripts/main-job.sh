#!/usr/bin/env bash
# The project's main job, run by `./scripts/fsd run`. Until the simulator lands it
# summarises and plots the built-in default track (FSG19).
set -euo pipefail
BUILD="$1"; shift
OUT="${FSD_OUT:-out}"
mkdir -p "$OUT"
"$BUILD/apps/fsd-track/fsd-track" info "$@"
"$BUILD/apps/fsd-track/fsd-track" plot "$@" -o "$OUT/track.png"
echo "wrote $OUT/track.png"

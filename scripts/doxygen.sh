#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the Doxygen API reference of include/fsd (docs/Doxyfile) and fails on any
# warning, printing them.
#   scripts/doxygen.sh [OUT_DIR]   (default build/doxygen; the HTML is OUT_DIR/html)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
OUT="${1:-build/doxygen}"
command -v doxygen >/dev/null || { echo "doxygen: not installed (scripts/install-deps.sh doxygen)" >&2; exit 1; }
mkdir -p "$OUT"
LOG="$OUT/warnings.log"
rm -f "$LOG"
{ cat docs/Doxyfile; echo "OUTPUT_DIRECTORY = $OUT"; echo "WARN_LOGFILE = $LOG"; } | doxygen - >"$OUT/doxygen.out" 2>&1 || {
  echo "doxygen: failed" >&2; cat "$OUT/doxygen.out" >&2; exit 1; }
# Warnings about the configuration itself go to the console, not to the log.
grep -i 'warning' "$OUT/doxygen.out" >>"$LOG" || true
if [ -s "$LOG" ]; then
  echo "doxygen: $(grep -c 'warning:' "$LOG") warning(s) in include/fsd:" >&2
  sed "s#$ROOT/##" "$LOG" >&2
  exit 1
fi
[ -f "$OUT/html/index.html" ] || { echo "doxygen: no $OUT/html/index.html" >&2; exit 1; }
echo "doxygen: no warnings; $(ls "$OUT/html" | wc -l) files in $OUT/html"

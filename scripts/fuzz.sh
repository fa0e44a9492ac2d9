#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan) and runs each one
# for a fixed time over its seed corpus. Fails when any target finds a crash, a leak, a
# sanitizer error, an input slower than the timeout or one that needs too much memory.
#
#   scripts/fuzz.sh [seconds-per-target] [target ...]
#
# Targets: track scenario dbc candump car_config (all by default); 30 s each by default.
# FSD_FUZZ_RUNS=N stops each target after N executions instead (the time still bounds it).
# The seed corpora tests/fuzz/corpus/<target>/ (scenario: also track/) are only read: inputs the fuzzer finds go to
# build/fuzz/work/<target>/, a crashing input to build/fuzz/artifacts/<target>/ (add it to
# the corpus and a unit test of its module, then fix it).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${FSD_JOBS:-$(nproc 2>/dev/null || echo 2)}"
SECONDS_PER_TARGET="${1:-30}"
[ $# -gt 0 ] && shift
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(track scenario dbc candump car_config)

# Inputs larger than real files of each kind only slow the search down.
declare -A MAX_LEN=([track]=24576 [scenario]=24576 [dbc]=8192 [candump]=4096 [car_config]=8192)

missing=()
for p in clang libclang-rt-dev; do  # libclang-rt-dev holds libFuzzer
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "fuzz: installing ${missing[*]}"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

launcher=()
[ -x /usr/local/bin/ccslot ] && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=/usr/local/bin/ccslot)
cmake --preset fuzz "${launcher[@]}" >/dev/null
cmake --build --preset fuzz -j "$JOBS"

failed=()
printf '\n%-11s %12s %9s %10s %8s\n' target executions seconds "exec/s" "rss MB"
for t in "${TARGETS[@]}"; do
  [ -n "${MAX_LEN[$t]:-}" ] || { echo "fuzz: unknown target '$t'" >&2; exit 64; }
  bin="build/fuzz/tests/fuzz/fsd_fuzz_$t"
  work="build/fuzz/work/$t"
  artifacts="build/fuzz/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  opts=(-max_total_time="$SECONDS_PER_TARGET" -timeout=25 -rss_limit_mb=2048 -max_len="${MAX_LEN[$t]}"
        -print_final_stats=1 -artifact_prefix="$artifacts/")
  [ -n "${FSD_FUZZ_RUNS:-}" ] && opts+=(-runs="$FSD_FUZZ_RUNS")
  log="build/fuzz/$t.log"
  start=$SECONDS
  rc=0
  seeds=()
  for d in "tests/fuzz/corpus/$t" $([ "$t" = scenario ] && echo tests/fuzz/corpus/track); do  # every track is a scenario seed too
    [ -d "$d" ] && seeds+=("$d")
  done
  "$bin" "${opts[@]}" "$work" "${seeds[@]}" >"$log" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  rss=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  line=$(printf '%-11s %12s %9s %10s %8s' "$t" "${runs:-?}" "$((SECONDS - start))" "${rate:-?}" "${rss:-?}")
  echo "$line"
  if [ "$rc" -ne 0 ]; then
    failed+=("$t")
    echo "--- $t failed (exit $rc); the end of $log:" >&2
    tail -40 "$log" >&2
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (inputs in build/fuzz/artifacts/)" >&2
  exit 1
fi
echo "fuzz: no crash in ${TARGETS[*]}"

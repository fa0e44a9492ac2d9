#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Examples test: install fsd from BUILD_DIR into a fresh prefix, then configure, build
# and run every examples/<module>/ project against it (as a team would copy one), and
# check the figures each prints as `result <name> <value>` against the bounds below,
# which state what the example demonstrates. Prints the build and run time of each.
#   tests/examples/run.sh BUILD_DIR [EXAMPLE...]   (default: every example in the table)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$(cd "$1" && pwd)"
shift
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT

# example  result-name  operator  bound. The bounds state requirements: a line or an
# estimate the car follows keeps a 1.4 m wide car inside a 3 m lane when it is within
# 0.8 m of the truth; the EKF must beat its best sensor (ratio < 1) and the SLAM map a
# single look at a cone (0.125 m at mid range); the cone fitter's covariance must tell
# the truth (mean NEES of a 2-D position about 2); the EBS and CAN
# figures are exact (rules' 10 m/s^2 and 0.2 s; values worked out by hand); the MPC must
# not fail a solve, and the full stack must drive its mission's laps and stop by itself
# with no fault, no cone down or out (each costs 2 s) and all four wheels on the track.
CHECKS="
ebs        healthy_checkup_passed   ==  1
ebs        healthy_stop_decel_mps2  >=  10
ebs        healthy_stop_reaction_s  <=  0.2
ebs        faulty_detected          ==  1
ebs        campaign_faults          >=  60
ebs        campaign_unsafe          ==  0
can        records                  ==  9
can        parse_errors             ==  1
can        decoded                  ==  7
can        unknown_ids              ==  1
can        short_frames             ==  1
can        gss_vx_max_mps           ==  10.2
can        imu_ax_min_mps2          ==  -1
can        as_state_driving         ==  1
estimation rms_ratio                <   1
estimation outage_s                 >=  5
estimation outage_error_m           <=  0.8
slam       map_rmse_m               <   0.125
slam       map_worst_m              <=  0.8
slam       extra_cones              <=  5
slam       extra_cones              >=  -5
slam       pose_error_m             <=  0.8
perception fits                     >=  100
perception depth_beats_mono         ==  1
perception nees                     >=  1
perception nees                     <=  3.5
planning   closed                   ==  1
planning   length_error_percent     <=  2
planning   max_offset_m             <=  0.8
control    laps_completed           >=  2
control    max_deviation_m          <=  0.8
control    failed_solves            ==  0
mission    finished                 ==  1
mission    laps_completed           ==  2
mission    cones_hit                ==  0
mission    off_course               ==  0
mission    max_deviation_m          <=  0.8
mission    stack_fault              ==  0
"
examples=("$@")
if [ ${#examples[@]} -eq 0 ]; then
  read -r -a examples <<<"$(awk 'NF {print $1}' <<<"$CHECKS" | uniq | tr '\n' ' ')"
fi

cmake --install "$BUILD" --prefix "$WORK/prefix" >/dev/null
failures=0
summary=""
for ex in "${examples[@]}"; do
  src="$ROOT/examples/$ex" bin="$WORK/build-$ex" out="$WORK/$ex.out"
  [ -f "$src/CMakeLists.txt" ] || { echo "examples: FAIL - no examples/$ex" >&2; exit 1; }
  t0=$SECONDS
  if ! { cmake -S "$src" -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$WORK/prefix" &&
         cmake --build "$bin"; } >"$WORK/$ex.build.log" 2>&1; then
    echo "examples: FAIL - examples/$ex does not build:" >&2; cat "$WORK/$ex.build.log" >&2; exit 1
  fi
  t1=$SECONDS
  exe="$(find "$bin" -maxdepth 1 -type f -perm -u+x -name '*_example' | head -n 1)"
  if ! (cd "$src" && "$exe") >"$out" 2>&1; then
    echo "examples: FAIL - examples/$ex exited non-zero:" >&2; cat "$out" >&2; failures=$((failures + 1)); continue
  fi
  t2=$SECONDS
  sed "s/^/  $ex | /" "$out"
  while read -r name key op bound; do
    [ "$name" = "$ex" ] || continue
    value="$(awk -v k="$key" '$1 == "result" && $2 == k {print $3}' "$out")"
    if [ -z "$value" ]; then
      echo "examples: FAIL - $ex printed no result '$key'" >&2; failures=$((failures + 1)); continue
    fi
    if ! awk -v v="$value" -v b="$bound" -v op="$op" 'BEGIN {
          ok = (op == "==") ? v == b : (op == "<=") ? v <= b : (op == ">=") ? v >= b : (op == "<") ? v < b : (op == ">") ? v > b : 0
          exit ok ? 0 : 1 }'; then
      echo "examples: FAIL - $ex: $key = $value, required $op $bound" >&2; failures=$((failures + 1))
    else
      echo "examples: $ex: $key = $value ($op $bound) ok"
    fi
  done <<<"$CHECKS"
  summary+="$(printf '%-12s build %4ss  run %4ss' "$ex" $((t1 - t0)) $((t2 - t1)))"$'\n'
done
printf '\nexamples: configure+build and run times\n%s' "$summary"
[ "$failures" -eq 0 ] || { echo "examples: $failures check(s) failed" >&2; exit 1; }
echo "examples: ok"

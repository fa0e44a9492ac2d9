#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# A killed campaign, resumed, ends with the same results.csv as an uninterrupted one:
#   fsd_campaign_resume.sh FSD_CAMPAIGN FSD_SIM DATA_DIR WORK_DIR [short]
# Four one-lap trackdrive cases with the real fsd-sim ("short": four acceleration runs, for
# the sanitizer build). The campaign is killed with SIGKILL (its simulations must die with
# it) and, in a second folder, stopped with SIGTERM (exit 130) once a case has finished;
# both are resumed with the same command.
set -euo pipefail
exe="$1" sim="$2" data="$3" work="$4" size="${5:-}"
rm -rf "$work"
mkdir -p "$work"
if [ "$size" = short ]; then
  layouts="  - handbook: true
    missions: [acceleration]
    sensor_seeds: 1-4"
else
  layouts="  - file: $data/tracks/pacsim/FSG19.yaml
    sensor_seeds: [1, 2]
  - generator: random
    seeds: 3-4"
fi
cat > "$work/c.yaml" <<YAML
name: resume
sim:
  laps: 1
layouts:
$layouts
criteria:
  finished: false
  max_doo: ~
  max_off_course: ~
YAML
fail() { echo "FAIL: $*" >&2; exit 1; }
run() { timeout 300 "$exe" run "$work/c.yaml" --fsd-sim "$sim" "$@"; }

run --out "$work/whole" -j 2 > "$work/whole.log"
timeout 60 "$exe" report "$work/whole" > /dev/null || fail "report of the uninterrupted campaign: exit $?"
[ "$(tail -n +2 "$work/whole/results.csv" | wc -l)" -eq 4 ] || fail "expected 4 rows in results.csv"

# Waits (at most 120 s) until DIR holds at least one finished case.
wait_for_a_case() {
  for _ in $(seq 1 1200); do
    compgen -G "$1/cases/*/result.json" > /dev/null && return 0
    sleep 0.1
  done
  fail "no case finished in $1 within 120 s"
}
# The fsd-sim processes that write into DIR (their --out holds DIR's path).
sims_in() { ps -eo pid=,args= | grep -F -- "--out $1/cases/" | grep -v grep || true; }

for sig in KILL TERM; do
  dir="$work/killed-$sig"
  # Not under timeout: the signal must reach fsd-campaign itself (ctest's TIMEOUT bounds it).
  "$exe" run "$work/c.yaml" --fsd-sim "$sim" --out "$dir" -j 1 > "$dir.log" 2>&1 &
  pid=$!
  wait_for_a_case "$dir"
  kill -s "$sig" "$pid"
  set +e
  wait "$pid"
  rc=$?
  set -e
  if [ "$sig" = TERM ]; then
    [ "$rc" -eq 130 ] || fail "SIGTERM: exit $rc, expected 130"
    grep -q "interrupted; run the same command again to resume" "$dir.log" || fail "SIGTERM: no resume hint"
  fi
  sleep 0.5
  [ -z "$(sims_in "$dir")" ] || fail "$sig: fsd-sim still running after the campaign died: $(sims_in "$dir")"
  done_before=$(ls -d "$dir"/cases/*/ 2>/dev/null | wc -l)
  [ "$done_before" -ge 1 ] && [ "$done_before" -lt 4 ] || fail "$sig: $done_before cases recorded before the kill"
  run --out "$dir" -j 2 > "$dir.resume.log"
  grep -q "$done_before done before" "$dir.resume.log" || fail "$sig: resumed run did not skip the $done_before finished cases"
  timeout 60 "$exe" report "$dir" > /dev/null || fail "$sig: report after resuming: exit $?"
  cmp "$work/whole/results.csv" "$dir/results.csv" || fail "$sig: results.csv differs from the uninterrupted campaign's"
  [ -z "$(find "$dir/cases" -maxdepth 1 -name '.*')" ] || fail "$sig: temporary folders left in $dir/cases"
  echo "$sig: killed after $done_before of 4 cases, resumed: results.csv identical"
done

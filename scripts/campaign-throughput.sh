#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Campaign throughput on this machine: one campaign at -j 1 and at -j 2 (or the given job
# counts), back to back, each into a fresh folder. Prints cases per hour for each and the
# scaling ratio, and checks that the results tables are identical.
#   scripts/campaign-throughput.sh [CAMPAIGN] [JOBS...]   (default campaigns/trackdrive-23.yaml 1 2)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
exe="${FSD_CAMPAIGN:-$root/build/release/apps/fsd-campaign/fsd-campaign}"
campaign="${1:-$root/campaigns/trackdrive-23.yaml}"
shift || true
jobs=("$@")
[ ${#jobs[@]} -gt 0 ] || jobs=(1 2)
tmp="$(mktemp -d /tmp/fsd-throughput.XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
first=""
declare -A rate
for j in "${jobs[@]}"; do
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  start=$(date +%s.%N)
  # The run's CPU time: fsd-campaign and every fsd-sim it waited for (RUSAGE_CHILDREN).
  cpu=$(python3 -c 'import resource, subprocess, sys
subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, check=True)
r = resource.getrusage(resource.RUSAGE_CHILDREN)
print(r.ru_utime + r.ru_stime)' "$exe" run "$campaign" --out "$tmp/j$j" -j "$j")
  end=$(date +%s.%N)
  "$exe" report "$tmp/j$j" > /dev/null || true
  n=$(tail -n +2 "$tmp/j$j/results.csv" | wc -l)
  rate[$j]=$(python3 -c "print(f'{$n * 3600 / ($end - $start):.0f}')")
  echo "-j $j: $n cases in $(python3 -c "print(f'{$end - $start:.1f}')") s = ${rate[$j]} cases/hour;" \
       "CPU $(python3 -c "print(f'{$cpu / $n:.1f}')") s per case (load average before: $load, after: $(cut -d' ' -f1-3 /proc/loadavg))"
  if [ -z "$first" ]; then first=$j; else cmp -s "$tmp/j$first/results.csv" "$tmp/j$j/results.csv" ||
    { echo "results.csv differs between -j $first and -j $j" >&2; exit 1; }; fi
done
for j in "${jobs[@]:1}"; do
  echo "scaling -j $j / -j $first: $(python3 -c "print(f'{${rate[$j]} / ${rate[$first]}:.2f}')") (results.csv identical)"
done

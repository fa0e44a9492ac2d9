#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The Slurm path of fsd-campaign on a real, single-node Slurm cluster started here:
# munged, slurmctld and slurmd with a generated slurm.conf and munge key in a temporary
# folder, on free local ports, stopped by their pids at the end. campaigns/smoke.yaml is
# submitted as a job array (fsd-campaign slurm --wait) and run locally; the two results.csv
# must be identical.
#   tests/slurm/slurm_campaign_test.sh [BUILD_DIR]   (default build/release; needs root
#   to install slurm-wlm and munge when they are missing)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$(cd "${1:-$root/build/release}" && pwd)"
campaign="$build/apps/fsd-campaign/fsd-campaign"
sim="$build/apps/fsd-sim/fsd-sim"
[ -x "$campaign" ] && [ -x "$sim" ] || { echo "slurm test: build fsd-campaign and fsd-sim in $build first" >&2; exit 2; }

missing=()
for p in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "slurm test: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive timeout 600 apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

tmp="$(mktemp -d /tmp/fsd-slurm-test.XXXXXX)"
pids=()
cleanup() {
  local rc=$?
  for (( i=${#pids[@]}-1; i>=0; i-- )); do kill "${pids[$i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  done
  if [ "$rc" -ne 0 ]; then
    echo "slurm test FAILED (exit $rc); logs:" >&2
    for f in "$tmp"/*.log "$tmp"/out-slurm/slurm/*.log; do [ -f "$f" ] && { echo "--- $f" >&2; tail -n 30 "$f" >&2; }; done
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT

free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
host="$(hostname -s)"
node=fsdci-node
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
chmod 700 "$tmp/munge"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
cat > "$tmp/slurm.conf" <<CONF
ClusterName=fsdci
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/pgid
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 RealMemory=1000 State=UNKNOWN
PartitionName=ci Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$tmp/slurm.conf"

munged -F -f --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/munged.log" --seed-file="$tmp/munge/munged.seed" > "$tmp/munged.out.log" 2>&1 &
pids+=($!)
timeout 20 bash -c "until [ -S '$tmp/munge/munge.socket' ]; do sleep 0.1; done"
slurmctld -D -c -f "$SLURM_CONF" > "$tmp/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D -N "$node" -f "$SLURM_CONF" > "$tmp/slurmd.out.log" 2>&1 &
pids+=($!)
timeout 60 bash -c 'until sinfo -h -N -o "%T" 2>/dev/null | grep -q idle; do sleep 0.5; done' ||
  { echo "slurm test: the node did not come up" >&2; exit 1; }
echo "slurm test: single-node cluster up ($SECONDS s)"

timeout 300 "$campaign" slurm "$root/campaigns/smoke.yaml" --out "$tmp/out-slurm" --partition ci --chunk 2 --wait \
  --fsd-sim "$sim" --job-name fsd-ci
echo "slurm test: job array done ($SECONDS s)"
timeout 300 "$campaign" run "$root/campaigns/smoke.yaml" --out "$tmp/out-local" -j 2 --fsd-sim "$sim" > /dev/null
echo "slurm test: local run done ($SECONDS s)"
for d in out-slurm out-local; do
  set +e
  timeout 60 "$campaign" report "$tmp/$d" > "$tmp/report-$d.log"
  rc=$?
  set -e
  [ "$rc" -le 1 ] || { echo "slurm test: report $d: exit $rc" >&2; exit 1; }
done
n=$(tail -n +2 "$tmp/out-slurm/results.csv" | grep -vc ',not run,' || true)
[ "$n" -eq 6 ] || { echo "slurm test: $n of 6 cases ran through Slurm" >&2; exit 1; }
cmp "$tmp/out-slurm/results.csv" "$tmp/out-local/results.csv" ||
  { echo "slurm test: results.csv differs between Slurm and the local run" >&2; diff "$tmp/out-slurm/results.csv" "$tmp/out-local/results.csv" >&2 || true; exit 1; }
ls "$tmp"/out-slurm/slurm/task-*.log > /dev/null
echo "slurm test: 6 cases through Slurm ($(ls "$tmp"/out-slurm/slurm/task-*.log | wc -l) array tasks) = the local run, results.csv identical ($SECONDS s)"

#!/usr/bin/env bash
# docs/scaling.md's Slurm job array on a real scheduler: starts munge and a single-node Slurm
# (slurmctld and slurmd, Debian's slurm-wlm) configured in a temporary folder, submits the
# doc's array script (4 shards) and, after it, the doc's merge script, exactly as the doc
# writes them, and checks that the fleet's observations and model equal those of one
# machine's `drillkit batch` over the same manifest: the table byte for byte, the model in
# every field but its `created` time. Stops the daemons and removes the folder after.
# Skips (exit 77) where the daemons cannot start: not root.
# Usage: slurm_fleet_test.sh DRILLKIT SOURCE_DIR
set -euo pipefail
drillkit=$1
source_dir=$2

if [[ $(id -u) -ne 0 ]]; then
  echo "SKIPPED: a single-node Slurm needs root to start slurmd and munged (CI runs as root)"
  exit 77
fi
for daemon in munged slurmctld slurmd sbatch; do
  command -v "$daemon" >/dev/null || {
    echo "FAILED: $daemon not found: scripts/setup.sh installs slurm-wlm and munge" >&2
    exit 1
  }
done

work=$(mktemp -d)
export SLURM_CONF=$work/slurm.conf
cleanup() {
  scontrol shutdown >/dev/null 2>&1 || true
  [[ -f $work/munged.pid ]] && kill "$(cat "$work/munged.pid")" 2>/dev/null || true
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT

# Two free ports on loopback for slurmctld and slurmd.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
ports = []
sockets = [socket.socket() for _ in range(2)]
for s in sockets:
    s.bind(("127.0.0.1", 0))
    ports.append(s.getsockname()[1])
print(*ports)')
host=$(hostname -s)
mkdir -p "$work/state" "$work/spool"

munged --force --socket="$work/munge.socket" --key-file=/etc/munge/munge.key \
  --pid-file="$work/munged.pid" --log-file="$work/munged.log" --seed-file="$work/munged.seed"
cat >"$SLURM_CONF" <<CONF
ClusterName=drillkit-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
DependencyParameters=kill_invalid_depend
SchedulerParameters=sched_interval=1
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 1 30); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %t | grep -q idle || {
  echo "FAILED: the Slurm node did not come up; slurmd.log says:" >&2
  tail -5 "$work/slurmd.log" >&2
  exit 1
}

# The fleet: 8 synthetic holes of the five rocks (feed steps, seeds 1-8).
mkdir -p "$work/holes"
holes=""
for seed in $(seq 1 8); do
  log=$work/holes/hole-$seed.flac
  "$drillkit" synth --model "$source_dir/samples/models/delta-mine-1990.json" \
    --strata "$source_dir/samples/strata/synthetic-test-bench.json" \
    --protocol "$source_dir/samples/protocols/feed-steps-five-rocks.json" \
    -o "$log" --seed "$seed" >/dev/null
  holes+="${holes:+, }{\"log\": \"$log\"}"
done
for place in cluster machine; do
  mkdir -p "$work/$place"
  cp "$source_dir/samples/models/delta-mine-1990.json" "$work/$place/base-model.json"
  cat >"$work/$place/fleet.json" <<JSON
{"schema": "drillkit.batch/1", "output_dir": "out", "run": ["observe"],
 "model": "$source_dir/samples/models/delta-mine-1990.json",
 "strata": "$source_dir/samples/strata/synthetic-test-bench.json",
 "holes": [$holes]}
JSON
done

# The doc's two scripts: the first and second sh blocks under "## Slurm".
/usr/bin/python3 - "$source_dir/docs/scaling.md" "$work/cluster" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
section = text.split("## Slurm", 1)[1].split("\n## ", 1)[0]
blocks = re.findall(r"```sh\n(.*?)```", section, re.S)
assert len(blocks) == 2, f"expected 2 sh blocks under ## Slurm, found {len(blocks)}"
open(f"{sys.argv[2]}/array.sh", "w").write(blocks[0])
open(f"{sys.argv[2]}/merge.sh", "w").write("#!/bin/bash\nset -euo pipefail\n" + blocks[1])
PY
grep -q -- '--array=0-3' "$work/cluster/array.sh" || {
  echo "FAILED: docs/scaling.md's array is not the 4 shards this test runs" >&2
  exit 1
}

export PATH=$(dirname "$drillkit"):$PATH
cd "$work/cluster"
array=$(sbatch --parsable --chdir="$work/cluster" array.sh)
if ! timeout 600 sbatch --wait --chdir="$work/cluster" --dependency="afterok:$array" merge.sh \
  >/dev/null; then
  echo "FAILED: the array or the merge failed; the jobs' output:" >&2
  tail -n 5 "$work"/cluster/slurm-*.out >&2
  exit 1
fi
shards=$(ls "$work"/cluster/slurm-"$array"_*.out | wc -l)
[[ $shards -eq 4 ]] || { echo "FAILED: $shards array tasks ran, expected 4" >&2; exit 1; }

cd "$work/machine"
drillkit batch fleet.json --jobs "$(nproc)" >/dev/null
bash "$work/cluster/merge.sh" >"$work/machine/merge.log" 2>&1

cmp "$work/cluster/fleet-observations.csv" "$work/machine/fleet-observations.csv" || {
  echo "FAILED: the cluster's fleet observations differ from one machine's" >&2
  exit 1
}
/usr/bin/python3 - "$work/cluster/fleet-model.json" "$work/machine/fleet-model.json" <<'PY'
import json, sys
def load(path):
    model = json.load(open(path))
    model.get("provenance", {}).pop("created", None)
    model.pop("created", None)
    return model
cluster, machine = load(sys.argv[1]), load(sys.argv[2])
if cluster != machine:
    sys.exit("FAILED: the cluster's fleet model differs from one machine's")
rocks = len(cluster.get("rocks", []))
rows = sum(1 for _ in open(sys.argv[1].replace("fleet-model.json", "fleet-observations.csv"))) - 1
print(f"PASSED: 4 Slurm array tasks and the merge job gave the one-machine fleet model "
      f"({rocks} rocks from {rows} observations of 8 holes), to the last digit")
PY

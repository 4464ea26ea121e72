#!/usr/bin/env bash
# A real single-node Slurm on localhost (munge, slurmctld, slurmd from Debian's packages, run
# as root from a scratch folder on their own ports, nothing under /etc): submits
# scripts/slurm/batch.sbatch as a job array of 4 tasks over the example scenes, waits for its
# merge job, checks the merged database holds exactly what a local batch stores, and stops
# what it started. Exits 77 (CTest's skip) with the reason where Slurm cannot start here.
#   slurm_batch_test.sh PRIMGRASP SOURCE_DIR
set -euo pipefail
primgrasp=$1
source=$2
skip() {
  echo "skipped: $*"
  exit 77
}
for tool in munged slurmctld slurmd sbatch squeue sinfo sqlite3; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (Debian packages slurm-wlm, munge, sqlite3)"
done
[ "$(id -u)" -eq 0 ] || skip "the test's Slurm runs its daemons and jobs as root; run as root"

work=$(mktemp -d /tmp/primgrasp_slurm.XXXXXX)
# munged wants its socket folder searchable by everyone
chmod 755 "$work"
stop_daemons() {
  for daemon in slurmd slurmctld munged; do
    [ -f "$work/$daemon.pid" ] && kill "$(cat "$work/$daemon.pid")" 2>/dev/null || true
  done
  sleep 1
  for daemon in slurmd slurmctld munged; do
    [ -f "$work/$daemon.pid" ] && kill -9 "$(cat "$work/$daemon.pid")" 2>/dev/null || true
  done
  rm -rf "$work"
}
trap stop_daemons EXIT
host=$(hostname -s)
# Ports of this run only, so parallel or leftover runs do not meet.
port=$((20000 + $$ % 20000))

dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge.key"
munged --key-file="$work/munge.key" --socket="$work/munge.socket" --pid-file="$work/munged.pid" \
  --log-file="$work/munged.log" --seed-file="$work/munge.seed" ||
  skip "munged did not start: $(tail -n 1 "$work/munged.log" 2>/dev/null)"

mkdir -p "$work/state" "$work/spool"
cat >"$work/slurm.conf" <<CONF
ClusterName=primgrasp-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge.socket
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF" || skip "slurmctld did not start: $(tail -n 1 "$work/slurmctld.log" 2>/dev/null)"
slurmd -f "$SLURM_CONF" || skip "slurmd did not start: $(tail -n 1 "$work/slurmd.log" 2>/dev/null)"
for _ in $(seq 60); do
  sinfo -h -o %t 2>/dev/null | grep -q idle && break
  sleep 0.5
done
sinfo -h -o %t | grep -q idle || skip "the Slurm node did not come up idle: $(tail -n 1 "$work/slurmd.log")"

objects=$work/objects.txt
ls "$source"/examples/scenes/*.json >"$objects"
"$primgrasp" batch "$objects" --db "$work/local.sqlite" --quiet >/dev/null

cd "$source"
array=$(PRIMGRASP="$primgrasp" PRIMGRASP_SLURM_DIR="$source/scripts/slurm" \
  sbatch --parsable --array=0-3 --chdir="$work" --output="$work/task-%a.log" \
  scripts/slurm/batch.sbatch "$objects" "$work/out")
echo "submitted job array $array"
for _ in $(seq 240); do
  [ -z "$(squeue -h -o %i 2>/dev/null)" ] && [ -f "$work/out/merge.log" ] && break
  sleep 0.5
done
if [ -n "$(squeue -h -o %i)" ]; then
  echo "FAILED: jobs still queued after 120 s:"
  squeue
  exit 1
fi
cat "$work/out/merge.log"
grep -q "4 shard(s) into" "$work/out/merge.log" || {
  echo "FAILED: the merge job did not merge"
  tail -n 5 "$work"/task-*.log "$work/slurmctld.log"
  exit 1
}
sqlite3 "$work/local.sqlite" <"$source/tests/support/database_content.sql" >"$work/local.txt"
sqlite3 "$work/out/grasps.sqlite" <"$source/tests/support/database_content.sql" >"$work/merged.txt"
rows=$(wc -l <"$work/local.txt")
[ "$rows" -gt 11 ] || {
  echo "FAILED: the local batch stored only $rows rows"
  exit 1
}
if ! diff -q "$work/local.txt" "$work/merged.txt" >/dev/null; then
  echo "FAILED: the merged database differs from the local batch"
  diff "$work/local.txt" "$work/merged.txt" | head -n 5
  exit 1
fi
echo "passed: the job array's merged database equals the local batch ($rows rows)"

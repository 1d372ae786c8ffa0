#!/bin/bash
# The `cluster` test: a one-node Slurm cluster (Debian's slurm-wlm and munge) brought up in a
# temporary folder, `nsq sweep SWEEP --slurm SHARDS` (default tests/cluster/cluster_sweep.yaml,
# 3) submitted to it with sbatch, and the merged result compared with the one-process sweep
# byte for byte.
# Needs root (munged runs as user munge, slurmd as root, as on a real node). Every daemon it
# starts is stopped by its pid on any exit, and the folder is removed. It never passes without
# running: a missing tool, a daemon that does not come up or a job that fails fail the test with
# the reason. Usage: tests/cluster/slurm_cluster.sh NSQ SOURCE_DIR [SWEEP [SHARDS]] (SWEEP
# relative to SOURCE_DIR).
set -u

nsq=${1:?usage: slurm_cluster.sh NSQ SOURCE_DIR}
source_dir=${2:?usage: slurm_cluster.sh NSQ SOURCE_DIR}
sweep=${3:-tests/cluster/cluster_sweep.yaml}
shards=${4:-3}
tmp=""
pids=()  # every daemon started, by pid

fail() {
  echo "cluster test FAILED: $*" >&2
  exit 1
}

show_logs() {
  [ -n "$tmp" ] || return 0
  for log in "$tmp"/munge/munged.log "$tmp"/slurm/slurmctld.log "$tmp"/slurm/slurmd.log \
    "$tmp"/out/slurm/logs/*.log; do
    [ -f "$log" ] && { echo "--- $log (last lines)"; tail -n 15 "$log"; } >&2
  done
}

# The processes of this cluster other than the script: slurmctld, slurmd, the slurmstepd and job
# processes they start, which all inherit SLURM_CONF=<this cluster's folder> (the script's own
# environment block never held it: it is set after the start).
cluster_pids() {
  local file
  found=()
  while read -r file; do
    file=${file#/proc/}
    found+=("${file%/environ}")
  done < <(grep -lxzF "SLURM_CONF=$tmp/slurm/slurm.conf" /proc/[0-9]*/environ 2> /dev/null)
}

# steps: how many processes of the cluster are neither a daemon we started nor slurmctld's own
# helper (slurmscriptd, its child): slurmstepd and the job processes.
job_processes() {
  local pid ppid
  steps=0
  cluster_pids
  for pid in "${found[@]}"; do
    [[ " ${pids[*]} " == *" $pid "* ]] && continue
    ppid=$(ps -o ppid= -p "$pid" 2> /dev/null) || continue
    [ "${ppid// /}" = "${pids[1]:-}" ] && continue
    steps=$((steps + 1))
  done
}

# Stops `pid` (TERM, then KILL after 10 s) and waits for it.
stop_pid() {
  kill -TERM "$1" 2>/dev/null
  for _ in $(seq 100); do kill -0 "$1" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$1" 2>/dev/null
  wait "$1" 2>/dev/null
}

# Cancels what is left in this cluster's queue, lets its job steps end (10 s at most), stops the
# daemons by pid (slurmd, slurmctld, munged), then any process of the cluster still there by pid,
# and removes the folder.
cleanup() {
  local status=$? i pid found steps
  trap - INT TERM HUP
  [ "$status" = 0 ] || show_logs
  unset SLURM_CONF  # from here on, no child of the script carries it
  if [ -n "$tmp" ] && [ -f "$tmp/slurm/slurm.conf" ]; then
    SLURM_CONF="$tmp/slurm/slurm.conf" timeout 10 scancel --quiet --user=root 2> /dev/null
    for _ in $(seq 100); do
      job_processes
      [ "$steps" = 0 ] && break
      sleep 0.1
    done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    stop_pid "${pids[i]}"
  done
  if [ -n "$tmp" ]; then
    cluster_pids
    for pid in "${found[@]}"; do
      echo "stopping a process of the cluster left behind: $pid" >&2
      stop_pid "$pid"
    done
    rm -rf "$tmp"
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'fail "interrupted"' INT TERM HUP

[ "$(id -u)" = 0 ] || fail "needs root: munged runs as user munge and slurmd as root"
for tool in munged setpriv slurmctld slurmd sbatch squeue sinfo scontrol scancel; do
  command -v "$tool" > /dev/null ||
    fail "$tool not found: install Debian's slurm-wlm and munge (make deps does)"
done
id munge > /dev/null 2>&1 || fail "no user munge: install Debian's munge"
[ -x "$nsq" ] || fail "$nsq: not an executable"
host=$(hostname -s) || fail "hostname -s failed"

# Two free TCP ports of our own, so that no other Slurm on the machine collides.
port_in_use() { ss -Htln "sport = :$1" 2>/dev/null | grep -q .; }
ctld_port=""
for ((p = 20000 + ($$ % 4000) * 2; p < 30000; p += 2)); do
  if ! port_in_use "$p" && ! port_in_use $((p + 1)); then ctld_port=$p; break; fi
done
[ -n "$ctld_port" ] || fail "no two free ports between 20000 and 30000"
slurmd_port=$((ctld_port + 1))

tmp=$(mktemp -d /tmp/nsq_cluster.XXXXXX) || fail "mktemp failed"
chmod 0755 "$tmp"  # munged's socket folder must be reachable by everyone
mkdir -p "$tmp/munge" "$tmp/slurm/state" "$tmp/slurm/spool"

# munge: its own key, socket, pid, log and seed files in the folder, run as user munge.
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none || fail "no munge key"
chown -R munge:munge "$tmp/munge"
chmod 0755 "$tmp/munge"
chmod 0400 "$tmp/munge/munge.key"
socket="$tmp/munge/munge.socket"
setpriv --reuid=munge --regid=munge --init-groups munged --foreground \
  --key-file="$tmp/munge/munge.key" --socket="$socket" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" > /dev/null 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$socket" ] && break; sleep 0.1; done
[ -S "$socket" ] || fail "munged did not create its socket in 5 s"

conf="$tmp/slurm/slurm.conf"
cat > "$conf" << EOF
ClusterName=nsqtest
SlurmctldHost=$host
SlurmUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
StateSaveLocation=$tmp/slurm/state
SlurmdSpoolDir=$tmp/slurm/spool
SlurmctldPidFile=$tmp/slurm/slurmctld.pid
SlurmdPidFile=$tmp/slurm/slurmd.pid
SlurmctldLogFile=$tmp/slurm/slurmctld.log
SlurmdLogFile=$tmp/slurm/slurmd.log
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$conf"

slurmctld -D -f "$conf" > /dev/null 2>&1 &
pids+=($!)
slurmd -D -f "$conf" > /dev/null 2>&1 &
pids+=($!)
state=""
for _ in $(seq 60); do
  state=$(sinfo -h -N -o %T 2>/dev/null)
  [ "$state" = idle ] && break
  sleep 0.5
done
[ "$state" = idle ] || fail "the node is not idle 30 s after slurmctld and slurmd started (sinfo: '$state')"

# The one-process sweep, then the same sweep's job script, submitted; from the source folder,
# where the sweep file's path (as given) is relative.
cd "$source_dir" || fail "cannot enter $source_dir"
"$nsq" sweep "$sweep" --jobs 1 --out "$tmp/local" > /dev/null || fail "the one-process sweep failed"
"$nsq" sweep "$sweep" --slurm "$shards" --time 5:00 --out "$tmp/out/slurm" > /dev/null ||
  fail "nsq sweep --slurm did not write the job script"
array=$(sbatch --parsable "$tmp/out/slurm/slurm.sh") || fail "sbatch refused the job script"
echo "submitted job array $array ($shards shards)"

# Wait until the queue is empty (the array, then the merge it submitted), 600 s at most.
for _ in $(seq 1200); do
  [ -z "$(squeue -h -o %i 2>/dev/null)" ] && [ -f "$tmp/out/slurm/logs/merge.log" ] && break
  sleep 0.5
done
[ -z "$(squeue -h -o %i)" ] || fail "jobs still queued after 600 s: $(squeue -h -o '%i %T %r')"
merge=$(head -n 1 "$tmp/out/slurm/logs/shard-0.log")
[[ $merge =~ ^[0-9]+$ ]] || fail "array task 0 did not submit the merge job (shard-0.log: '$merge')"
for job in "$array" "$merge"; do
  states=$(scontrol show job "$job" | grep -o 'JobState=[A-Z_]*' | sort -u | tr '\n' ' ')
  [ "$states" = "JobState=COMPLETED " ] || fail "job $job ended as: $states"
done
echo "array $array and merge job $merge completed"

status=0
for file in summary.csv batch.json aggregate.csv paired.csv report.md; do
  if cmp "$tmp/local/$file" "$tmp/out/slurm/$file"; then
    echo "$file: the merged shards equal the one-process sweep byte for byte"
  else
    echo "$file: the merged shards differ from the one-process sweep" >&2
    status=1
  fi
done
rows=$(($(wc -l < "$tmp/out/slurm/summary.csv") - 1))
[ "$rows" -gt "$shards" ] || fail "summary.csv has $rows runs, not more than the $shards shards"
[ "$status" = 0 ] || fail "merged result differs"
echo "cluster test passed"

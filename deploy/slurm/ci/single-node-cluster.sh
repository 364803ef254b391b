#!/usr/bin/env bash
# Starts (or stops) a private single-node Slurm cluster on this machine for tests:
# its own munge key and socket, its own slurm.conf, state and logs under one directory,
# no systemd. The daemons run as the calling user (root is not needed; jobs then run as that
# user only). Every daemon's pid is recorded so `stop` ends exactly what `start` began.
#
#   single-node-cluster.sh start DIR   -> prints `export SLURM_CONF=DIR/slurm.conf`
#   single-node-cluster.sh stop DIR    -> cancels its jobs, stops its daemons and what they run
set -euo pipefail

action=${1:?usage: single-node-cluster.sh start|stop DIR}
dir=${2:?usage: single-node-cluster.sh start|stop DIR}
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)

# kill_pids PID...: SIGTERM to all, up to 5 s for them to exit, then SIGKILL.
kill_pids() {
  local pid live
  for pid in "$@"; do kill "$pid" 2>/dev/null || true; done
  for _ in $(seq 50); do
    live=0
    for pid in "$@"; do kill -0 "$pid" 2>/dev/null && live=1; done
    [ "$live" = 0 ] && return 0
    sleep 0.1
  done
  for pid in "$@"; do kill -9 "$pid" 2>/dev/null || true; done
}

# descendants PID...: the given pids and all their descendants (from /proc/*/stat).
descendants() {
  local -A keep=()
  local pid stat ppid grew=1
  for pid in "$@"; do keep[$pid]=1; done
  while [ "$grew" = 1 ]; do
    grew=0
    for stat in /proc/[0-9]*/stat; do
      read -r pid _ _ ppid _ 2>/dev/null <"$stat" || continue
      if [ -n "${keep[$ppid]:-}" ] && [ -z "${keep[$pid]:-}" ]; then keep[$pid]=1; grew=1; fi
    done
  done
  echo "${!keep[@]}"
}

stop() {
  local pids=() pid name proc comm jobs fd
  export SLURM_CONF="$dir/slurm.conf"
  # Jobs still in this cluster are cancelled first, so that slurmd ends their processes.
  if [ -f "$dir/slurmctld.pid" ] && jobs=$(squeue -h -o %i 2>/dev/null) && [ -n "$jobs" ]; then
    # shellcheck disable=SC2086
    scancel $jobs 2>/dev/null || true
    for _ in $(seq 100); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.2; done
  fi
  # Job step daemons (slurmstepd) that are left, with what they run: ours are the ones
  # holding this cluster's log file open.
  for proc in /proc/[0-9]*; do
    read -r comm 2>/dev/null <"$proc/comm" || continue
    [ "$comm" = slurmstepd ] || continue
    for fd in "$proc"/fd/*; do
      case "$(readlink "$fd" 2>/dev/null)" in "$dir/log/"*) pids+=("${proc#/proc/}"); break ;; esac
    done
  done
  # shellcheck disable=SC2046
  [ ${#pids[@]} -eq 0 ] || kill_pids $(descendants "${pids[@]}")
  pids=()
  for name in slurmd slurmctld munged; do
    [ -f "$dir/$name.pid" ] || continue
    pid=$(cat "$dir/$name.pid")
    # Only if the pid still names that daemon (not a reused pid).
    [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ] && pids+=("$pid")
  done
  [ ${#pids[@]} -eq 0 ] || kill_pids "${pids[@]}"
  rm -f "$dir"/{slurmd,slurmctld,munged}.pid
}

if [ "$action" = stop ]; then stop; exit 0; fi
[ "$action" = start ] || { echo "unknown action $action" >&2; exit 2; }

for tool in munged mungekey slurmctld slurmd sinfo; do
  command -v "$tool" >/dev/null || { echo "missing $tool: install munge slurmctld slurmd slurm-client" >&2; exit 2; }
done

mkdir -p "$dir"/{munge,state,spool,log}
chmod 700 "$dir/munge"
[ -f "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null
chmod 600 "$dir/munge/munge.key"
munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
  --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/seed" \
  --force

node=$(hostname -s)
cpus=$(nproc)
mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 / 2 ))
# Below Linux's ephemeral range (32768-60999), away from the test's tcopt ports (26000-31999).
ctld_port=$(( 20000 + 2 * (RANDOM % 3000) ))
slurmd_port=$(( ctld_port + 1 ))
cat > "$dir/slurm.conf" <<CONF
ClusterName=tcopt-test
SlurmctldHost=$node(127.0.0.1)
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=$node Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -c -f "$SLURM_CONF" || { echo "slurmctld did not start; logs in $dir/log" >&2; tail -20 "$dir/log/slurmctld.log" >&2; stop; exit 1; }
slurmd -f "$SLURM_CONF" || { echo "slurmd did not start; logs in $dir/log" >&2; tail -20 "$dir/log/slurmd.log" >&2; stop; exit 1; }
# Up to 60 s for slurmd to register (slow on a loaded machine).
for _ in $(seq 300); do
  if sinfo -h -o %T 2>/dev/null | grep -qE "^idle"; then
    echo "export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.2
done
echo "single-node cluster did not become idle within 60 s; logs in $dir/log" >&2
sinfo >&2 || true
for f in "$dir"/log/*.log; do echo "--- $f" >&2; tail -20 "$f" >&2; done
stop
exit 1

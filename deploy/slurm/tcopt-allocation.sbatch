#!/usr/bin/env bash
# tcopt inside one Slurm allocation: the coordinator on the first node (this batch step),
# one worker per allocated task started with srun (one job step per worker, so the scheduler
# can pre-empt or cancel a worker alone), then the given tcopt command run against the
# coordinator. Results and the campaign store go to a shared directory.
#
#   sbatch --ntasks=64 deploy/slurm/tcopt-allocation.sbatch RUN_DIR tcopt-command [args...]
#   e.g. sbatch -n 64 deploy/slurm/tcopt-allocation.sbatch /shared/runs/r1 \
#          sweep cases/paper-route.json --grid grid.json --out /shared/runs/r1/sweep
#
# The tcopt command is given the coordinator's client endpoint and the keys as
# `--to ENDPOINT --keys RUN_DIR/keys`.
# Environment (all optional):
#   TCOPT_BIN         tcopt binary (default: tcopt on PATH)
#   TCOPT_BIND_HOST   address of the first node that the workers reach (default: its first
#                     interface address from `hostname -I`)
#   TCOPT_PORT        worker port (default 5555); the client port is TCOPT_PORT + 1
#   TCOPT_WORKER_JITTER_S  upper bound of each worker's random start delay (default 5)
#   TCOPT_LOG_LEVEL   log level of the coordinator and the workers (default info; debug
#                     logs every job sent and every result received)
#SBATCH --job-name=tcopt
#SBATCH --output=tcopt-%j.out
set -euo pipefail

run_dir=${1:?usage: tcopt-allocation.sbatch RUN_DIR TCOPT-COMMAND [ARGS...]}
shift
[ $# -ge 1 ] || { echo "tcopt-allocation: no tcopt command given" >&2; exit 2; }
tcopt=${TCOPT_BIN:-tcopt}
host=${TCOPT_BIND_HOST:-$(hostname -I | awk '{print $1}')}
port=${TCOPT_PORT:-5555}
api_port=$((port + 1))
jitter=${TCOPT_WORKER_JITTER_S:-5}
log_level=${TCOPT_LOG_LEVEL:-info}
ntasks=${SLURM_NTASKS:-1}
worker_endpoint="tcp://$host:$port"
api_endpoint="tcp://$host:$api_port"

mkdir -p "$run_dir"/{store,log}
keys="$run_dir/keys"
# CURVE keys for every run: the coordinator binds a non-loopback address on a shared network.
[ -f "$keys/server.secret" ] || "$tcopt" keys --out "$keys" >/dev/null
chmod -R go-rwx "$keys"

"$tcopt" coordinator --bind "$worker_endpoint" --api "$api_endpoint" --store "$run_dir/store" \
  --keys "$keys" --log-level "$log_level" >"$run_dir/log/coordinator.log" 2>&1 &
coordinator_pid=$!

worker_steps=()
cleanup() {
  for pid in "${worker_steps[@]}"; do kill "$pid" 2>/dev/null || true; done
  kill "$coordinator_pid" 2>/dev/null || true
  wait 2>/dev/null || true
}
trap cleanup EXIT

# One job step per worker. The worker retries with jitter: a random delay before the first
# start spreads the connections of a large allocation, and a worker that exits abnormally
# (node trouble, not a cancel) is restarted after a growing delay.
for i in $(seq 0 $((ntasks - 1))); do
  srun --ntasks=1 --nodes=1 --exclusive --kill-on-bad-exit=0 --job-name="tcopt-worker-$i" \
    --output="$run_dir/log/worker-$i.log" \
    bash -c '
      sleep "$(awk -v m="$1" "BEGIN{srand(); print rand()*m}")"
      delay=1
      for attempt in 1 2 3 4 5; do
        "$2" worker --connect "$3" --keys "$4" --id "slurm-$SLURM_JOB_ID-$5" --log-level "$6" &&
          exit 0
        code=$?
        [ $code -ge 128 ] && exit $code   # killed by a signal: the scheduler wants it gone
        sleep $delay; delay=$((delay * 2))
      done
      exit 1' worker "$jitter" "$tcopt" "$worker_endpoint" "$keys" "$i" "$log_level" &
  worker_steps+=($!)
done

set +e
"$tcopt" "$@" --to "$api_endpoint" --keys "$keys"
status=$?
set -e
echo "tcopt-allocation: '$*' exited with $status; store in $run_dir/store"
exit $status

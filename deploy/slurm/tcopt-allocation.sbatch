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
#
# Hosted optimisations: with the command `serve` instead, the allocation runs no command of
# its own. It writes RUN_DIR/endpoint ("ENDPOINT SLURM_JOB_ID") once its coordinator answers,
# and a login-node script (deploy/slurm/submit-hosted.sh) hands it optimisations and exits.
# The coordinator runs them and resumes them after its own restart on the same RUN_DIR; the
# allocation ends TCOPT_IDLE_EXIT_S after the last optimisation listed in
# RUN_DIR/hosted-ids has ended (or at its time limit):
#
#   sbatch -n 64 --time=2-00:00:00 deploy/slurm/tcopt-allocation.sbatch /shared/runs/h1 serve
#   deploy/slurm/submit-hosted.sh /shared/runs/h1 cases/paper-route.json   # prints the id
# Environment (all optional):
#   TCOPT_BIN         tcopt binary (default: tcopt on PATH)
#   TCOPT_BIND_HOST   address of the first node that the workers reach (default: its first
#                     interface address from `hostname -I`)
#   TCOPT_PORT        worker port (default 5555); the client port is TCOPT_PORT + 1
#   TCOPT_WORKER_JITTER_S  upper bound of each worker's random start delay (default 5)
#   TCOPT_LOG_LEVEL   log level of the coordinator and the workers (default info; debug
#                     logs every job sent and every result received)
#   TCOPT_IDLE_EXIT_S serve only: end this long after every listed optimisation has ended
#                     (default 600; the allocation waits for a first one however long)
#   TCOPT_POLL_S      serve only: how often the listed optimisations are asked (default 10)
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
if [ "$1" = serve ]; then
  [ $# -eq 1 ] || { echo "tcopt-allocation: serve takes no arguments" >&2; exit 2; }
  # An endpoint file left by an allocation that was killed names a coordinator that is gone.
  rm -f "$run_dir/endpoint"
fi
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
if [ "$1" = serve ]; then
  # The endpoint goes away with this allocation, also when its time limit ends it (SIGTERM).
  trap 'rm -f "$run_dir/endpoint"; cleanup' EXIT
  trap 'exit 143' TERM
fi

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

# serve: the endpoint file once the coordinator answers, then wait until every optimisation
# handed to it (RUN_DIR/hosted-ids, one id a line, appended by submit-hosted.sh) has ended.
serve() {
  local idle_exit_s=${TCOPT_IDLE_EXIT_S:-600} poll_s=${TCOPT_POLL_S:-10} idle_since="" id state
  until "$tcopt" status 0 --to "$api_endpoint" --keys "$keys" --timeout-s 2 >/dev/null 2>&1; do
    kill -0 "$coordinator_pid" 2>/dev/null || {
      echo "tcopt-allocation: the coordinator exited; see $run_dir/log/coordinator.log" >&2
      return 1
    }
    sleep 1
  done
  echo "$api_endpoint ${SLURM_JOB_ID:-0}" >"$run_dir/endpoint.tmp"
  mv "$run_dir/endpoint.tmp" "$run_dir/endpoint"
  echo "tcopt-allocation: serving hosted optimisations on $api_endpoint (keys $keys)"
  while kill -0 "$coordinator_pid" 2>/dev/null; do
    local open=0 listed=0
    if [ -f "$run_dir/hosted-ids" ]; then
      while read -r id; do
        [[ "$id" =~ ^[0-9]+$ ]] || continue
        listed=$((listed + 1))
        state=$("$tcopt" status --optimisation "$id" --to "$api_endpoint" --keys "$keys" \
          2>/dev/null | sed -n 's/.*"state":"\([a-z]*\)".*/\1/p')
        case "$state" in done | failed | cancelled) ;; *) open=$((open + 1)) ;; esac
      done <"$run_dir/hosted-ids"
    fi
    if [ "$listed" -gt 0 ] && [ "$open" -eq 0 ]; then
      idle_since=${idle_since:-$(date +%s)}
      if [ $(($(date +%s) - idle_since)) -ge "$idle_exit_s" ]; then
        echo "tcopt-allocation: all $listed hosted optimisation(s) ended; idle for ${idle_exit_s} s"
        return 0
      fi
    else
      idle_since=""
    fi
    sleep "$poll_s"
  done
  echo "tcopt-allocation: the coordinator exited; see $run_dir/log/coordinator.log" >&2
  return 1
}

set +e
if [ "$1" = serve ]; then
  serve
else
  "$tcopt" "$@" --to "$api_endpoint" --keys "$keys"
fi
status=$?
set -e
echo "tcopt-allocation: '$*' exited with $status; store in $run_dir/store"
exit $status

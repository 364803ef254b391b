#!/usr/bin/env bash
# End-to-end test of deploy/slurm/tcopt-allocation.sbatch on a real single-node Slurm cluster
# started for this test (munge, slurmctld, slurmd from Debian; own key, config, ports and
# state in a temporary directory; every daemon stopped by its pid at the end, also on failure):
#  1. a small real sweep runs to completion: every job has an ok result;
#  2. a coordinator started outside Slurm, workers from deploy/slurm/tcopt-workers.sbatch as a
#     job array joining it: the same sweep, sent by a client, completes;
#  3. the allocation script again, and worker step 0 is cancelled (scancel of the job step) while
#     it holds a job that is being evaluated: the coordinator re-dispatches that job to the
#     other worker and every job completes exactly once;
#  4. hosted optimisations: the allocation script with `serve` (a coordinator and 2 workers),
#     and deploy/slurm/submit-hosted.sh run from a "login shell" in a session of its own: it
#     prints the optimisation's id and exits while the search has not ended, the session is
#     then killed (SIGKILL to its process group), and the optimisation still runs to done, its
#     outputs fetched with tcopt results; the allocation then ends by itself, idle.
# Everything binds to 127.0.0.1. Fails (does not skip) when Slurm is missing or cannot start.
# usage: slurm_allocation_test.sh TCOPT_BINARY SOURCE_DIR
set -euo pipefail
tcopt=$(readlink -f "$1")
src=$(readlink -f "$2")
data="$src/tests/deploy/data"
started=$(date +%s)
for tool in munged mungekey slurmctld slurmd sbatch squeue scancel sinfo; do
  command -v "$tool" >/dev/null || {
    echo "FAIL: $tool not found: Slurm is needed (bash scripts/install-deps.sh installs" \
      "munge slurmctld slurmd slurm-client)" >&2
    exit 1
  }
done

work=$(mktemp -d /tmp/tcopt-slurm-test.XXXXXX)
cluster="$work/cluster"
ok_to_remove=0

show_logs() {
  for f in "$work"/*/log/*.log "$work"/*.out; do
    [ -f "$f" ] && { echo "--- $f (last 30 lines)"; tail -30 "$f"; }
  done
  for f in "$work"/*/store/optimisations/*/optimise.log "$work"/login/submit.*; do
    [ -f "$f" ] && { echo "--- $f (last 30 lines)"; tail -30 "$f"; }
  done
  return 0
}

coordinator_pid=""
login_pid=""
cleanup() {
  set +e
  # The "login shell" of the hosted phase: its whole session, by its leader's pid.
  if [ -n "$login_pid" ]; then kill -KILL -- "-$login_pid" 2>/dev/null; fi
  # The coordinator of the worker-array phase runs outside Slurm.
  if [ -n "$coordinator_pid" ]; then kill "$coordinator_pid"; wait "$coordinator_pid"; fi
  # Cancels what is left in the cluster, then stops every process it started, by pid.
  bash "$src/deploy/slurm/ci/single-node-cluster.sh" stop "$cluster"
  if [ "$ok_to_remove" = 1 ]; then rm -rf "$work"; else echo "test files kept in $work"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

fail() {
  echo "FAIL: $*" >&2
  show_logs >&2
  exit 1
}

cluster_env=$(bash "$src/deploy/slurm/ci/single-node-cluster.sh" start "$cluster") ||
  fail "the single-node Slurm cluster did not start"
eval "$cluster_env"
echo "single-node cluster up in $(($(date +%s) - started)) s ($SLURM_CONF)"

export TCOPT_BIN="$tcopt" TCOPT_BIND_HOST=127.0.0.1 TCOPT_WORKER_JITTER_S=1
# Debug lines of the coordinator name every dispatch ("job N -> WORKER") and every result
# ("job N ok from WORKER"): the test reads them to cancel mid-job and to count completions.
export TCOPT_LOG_LEVEL=debug

# submit RUN_NAME CASE GRID_FILE: submits the allocation script with 2 tasks (2 workers) and
# a sweep of the grid; prints the Slurm job id.
submit() {
  local run="$work/$1" port
  port=$((26000 + 2 * (RANDOM % 3000)))  # and port + 1; the cluster's are below 26000
  TCOPT_PORT=$port sbatch --parsable --ntasks=2 --job-name="tcopt-test-$1" \
    --output="$work/$1.out" "$src/deploy/slurm/tcopt-allocation.sbatch" "$run" \
    sweep "$2" --grid "$(cat "$3")" --out "$run/sweep" --timeout-s 400
}

# The whole test fails by itself well before ctest's TIMEOUT (600 s) would kill it without
# the cleanup.
budget_s=540
check_budget() {
  [ $(($(date +%s) - started)) -lt "$budget_s" ] || fail "test still running after $budget_s s ($1)"
}

wait_for_job() {  # wait_for_job ID SECONDS
  local t0
  t0=$(date +%s)
  while [ $(($(date +%s) - t0)) -lt "$2" ]; do
    [ -z "$(squeue -h -j "$1" 2>/dev/null)" ] && return 0
    check_budget "waiting for Slurm job $1"
    sleep 0.5
  done
  fail "Slurm job $1 still in the queue after $2 s"
}

# check_results RUN_NAME EXPECTED: RUN_NAME/sweep/results.csv has EXPECTED rows, all ok, no
# coefficient set twice, and the coordinator recorded EXPECTED results, one per job.
check_results() {
  local run="$work/$1" csv="$work/$1/sweep/results.csv" rows ok distinct
  [ -f "$csv" ] || fail "$1: no $csv"
  read -r rows ok distinct < <(awk -F, '
    NR == 1 { for (i = 1; i <= NF; i++) { if ($i == "status") s = i; if ($i ~ /^coef_[0-9]+$/) a = a " " i }
              next }
    { n++; if ($s == "ok") k++; key = ""; split(a, c, " "); for (j in c) key = key "," $c[j];
      if (!(key in seen)) { seen[key] = 1; d++ } }
    END { print n + 0, k + 0, d + 0 }' "$csv")
  [ "$rows" -eq "$2" ] || fail "$1: results.csv has $rows rows, expected $2"
  [ "$ok" -eq "$2" ] || fail "$1: $ok of $2 results ok"
  [ "$distinct" -eq "$2" ] || fail "$1: $distinct distinct coefficient sets in $2 rows"
  local completions repeated ignored
  completions=$(grep -cE "coordinator: job [0-9]+ [a-z_]+ from " "$run/log/coordinator.log" || true)
  repeated=$(grep -oE "coordinator: job [0-9]+ [a-z_]+ from " "$run/log/coordinator.log" |
    awk '{print $3}' | sort | uniq -d | wc -l)
  ignored=$(grep -c "ignored (already done" "$run/log/coordinator.log" || true)
  [ "$completions" -eq "$2" ] || fail "$1: coordinator recorded $completions results, expected $2"
  [ "$repeated" -eq 0 ] || fail "$1: $repeated job(s) completed more than once"
  [ "$ignored" -eq 0 ] || fail "$1: $ignored duplicate result(s) reached the coordinator"
}

# 1. A small sweep runs to the end.
t0=$(date +%s)
expected_small=$(cat "$data/slurm-grid-small.count")
job=$(submit small "$data/slurm-case.json" "$data/slurm-grid-small.txt") || fail "sbatch refused the small sweep"
wait_for_job "$job" 300
grep -q "exited with 0" "$work/small.out" || fail "small: the sweep in the batch script did not exit 0"
check_results small "$expected_small"
echo "small sweep (Slurm job $job): $expected_small of $expected_small jobs ok, each once," \
  "in $(($(date +%s) - t0)) s"

# 2. A long-lived coordinator outside Slurm, workers from a job array
# (deploy/slurm/tcopt-workers.sbatch) joining it, the sweep a client of that coordinator.
t0=$(date +%s)
run="$work/array"
mkdir -p "$run/log"
"$tcopt" keys --out "$run/keys" >/dev/null
port=$((26000 + 2 * (RANDOM % 3000)))
"$tcopt" coordinator --bind "tcp://127.0.0.1:$port" --api "tcp://127.0.0.1:$((port + 1))" \
  --store "$run/store" --keys "$run/keys" --log-level debug >"$run/log/coordinator.log" 2>&1 &
coordinator_pid=$!
job=$(sbatch --parsable --array=0-1 --job-name=tcopt-test-array \
  --output="$run/log/worker-%a.log" "$src/deploy/slurm/tcopt-workers.sbatch" \
  "tcp://127.0.0.1:$port" "$run/keys") || fail "sbatch refused the worker array"
"$tcopt" sweep "$data/slurm-case.json" --grid "$(cat "$data/slurm-grid-small.txt")" \
  --to "tcp://127.0.0.1:$((port + 1))" --keys "$run/keys" --out "$run/sweep" --timeout-s 300 \
  >"$work/array.out" 2>&1 || fail "array: the sweep through the long-lived coordinator failed"
check_results array "$expected_small"
# The sweep can end before Slurm has started every task of the array (its jobs take
# milliseconds each): wait, with a deadline, for each task to join.
for task in 0 1; do
  join_deadline=$(($(date +%s) + 120))
  until grep -q "coordinator: worker slurm-${job}-$task joined" "$run/log/coordinator.log"; do
    [ "$(date +%s)" -lt "$join_deadline" ] ||
      fail "array: task $task of Slurm job $job never joined the coordinator (waited 120 s)"
    sleep 0.2
  done
done
others=$(grep -E "coordinator: job [0-9]+ [a-z_]+ from " "$run/log/coordinator.log" |
  grep -vcE "from slurm-${job}-[01]\$" || true)
[ "$others" -eq 0 ] || fail "array: $others result(s) from workers outside the array"
scancel "$job" || fail "scancel of the worker array $job failed"
wait_for_job "$job" 60
kill -0 "$coordinator_pid" 2>/dev/null || fail "array: the coordinator died with its workers"
kill "$coordinator_pid"
wait "$coordinator_pid" || fail "array: the coordinator did not stop cleanly on SIGTERM"
coordinator_pid=""
echo "worker array (Slurm job $job, 2 tasks) joined a coordinator outside Slurm:" \
  "$expected_small of $expected_small jobs ok, each once, in $(($(date +%s) - t0)) s"

# 3. Worker step 0 cancelled while a job it holds is being evaluated.
t0=$(date +%s)
expected=$(cat "$data/slurm-grid-cancel.count")
job=$(submit cancel "$data/slurm-case-sleeping.json" "$data/slurm-grid-cancel.txt") || fail "sbatch refused the second sweep"
log="$work/cancel/log/coordinator.log"
worker0="slurm-$job-0"
# sent_to_worker0 / done_by_worker0: job ids the coordinator sent to worker 0, in order, and
# those it recorded a result for from worker 0 (its log goes to stderr, unbuffered).
sent_to_worker0() { grep -oE "coordinator: job [0-9]+ -> $worker0\$" "$log" 2>/dev/null | awk '{print $3}'; }
done_by_worker0() { grep -oE "coordinator: job [0-9]+ [a-z_]+ from $worker0\$" "$log" 2>/dev/null | awk '{print $3}'; }
unfinished_on_worker0() { sent_to_worker0 | grep -vxF -f <(done_by_worker0; echo none) || true; }

# The step id first, so that nothing slow stands between seeing a job and cancelling.
step=""
while [ -z "$step" ]; do
  check_budget "waiting for job step tcopt-worker-0"
  [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && fail "Slurm job $job ended before its worker step 0 was seen"
  step=$(squeue -h -s -j "$job" -o "%i %j" 2>/dev/null | awk '$2 == "tcopt-worker-0" {print $1}')
  [ -n "$step" ] || sleep 0.1
done
while [ -z "$(unfinished_on_worker0)" ]; do
  check_budget "waiting for worker 0 to be sent a job"
  grep -q "exited with" "$work/cancel.out" 2>/dev/null && fail "the sweep ended before worker 0 got a job"
  sleep 0.05
done
# Worker 0 holds its jobs (one evaluated, one queued behind it; each sleeps 3 s whatever the
# machine's speed), so the cancel follows at once.
scancel "$step" || fail "scancel $step failed"
cancelled_at=$(date +%T.%N)
echo "cancelled job step $step (worker $worker0) at ${cancelled_at:0:12}"

wait_for_job "$job" 400
grep -q "exited with 0" "$work/cancel.out" || fail "cancel: the sweep in the batch script did not exit 0"
check_results cancel "$expected"
lost=$(grep -oE "coordinator: worker $worker0 lost \(.*\); [1-9][0-9]* job\(s\) to re-dispatch" "$log") ||
  fail "the coordinator did not report worker $worker0 lost with jobs to re-dispatch"
echo "$lost"
# The jobs worker 0 held when it was cancelled: sent to it, no result from it. Worker 0 runs
# one job at a time in the order received and had finished every job before the first of
# these, so it was evaluating that one when the step was cancelled.
mapfile -t interrupted < <(unfinished_on_worker0)
[ ${#interrupted[@]} -ge 1 ] || fail "worker 0 held no job when it was cancelled"
grep -q "worker $worker0: job j${interrupted[0]}\$" "$work/cancel/log/worker-0.log" ||
  fail "worker 0 never received job ${interrupted[0]}"
for id in "${interrupted[@]}"; do
  grep -qE "coordinator: job $id re-queued" "$log" || fail "job $id of the cancelled worker was not re-queued"
  finisher=$(grep -oE "coordinator: job $id [a-z_]+ from [^ ]+" "$log" | awk '{print $NF}')
  [ "$finisher" = "slurm-$job-1" ] || fail "job $id finished on '$finisher', expected slurm-$job-1"
done
echo "sweep with a cancelled worker (Slurm job $job): $expected of $expected jobs ok, each" \
  "completed once; job ${interrupted[0]} was being evaluated on worker 0 when it was cancelled;" \
  "re-queued and run on slurm-$job-1: ${interrupted[*]}; in $(($(date +%s) - t0)) s"
# 4. Hosted optimisations: submitted from a login shell that is killed once the script has
# returned; the coordinator allocation runs the search to its end, then ends by itself.
t0=$(date +%s)
run="$work/hosted"
login="$work/login"
mkdir -p "$login"
port=$((26000 + 2 * (RANDOM % 3000)))
job=$(TCOPT_PORT=$port TCOPT_IDLE_EXIT_S=1 TCOPT_POLL_S=1 sbatch --parsable --ntasks=2 \
  --job-name=tcopt-test-hosted --output="$work/hosted.out" \
  "$src/deploy/slurm/tcopt-allocation.sbatch" "$run" serve) ||
  fail "sbatch refused the coordinator allocation (serve)"
# The login shell: a session of its own (setsid), which outlives the script it ran, as a
# terminal's shell does, until it is killed.
setsid bash -c '"$1" "$2" "$3" >"$4/submit.out" 2>"$4/submit.err"; echo $? >"$4/submit.rc"
  exec sleep 600' login "$src/deploy/slurm/submit-hosted.sh" "$run" \
  "$data/slurm-hosted-case.json" "$login" &
login_pid=$!
until [ -s "$login/submit.rc" ]; do
  check_budget "waiting for submit-hosted.sh to return"
  kill -0 "$login_pid" 2>/dev/null || fail "the login shell ended before submit-hosted.sh returned"
  sleep 0.2
done
[ "$(cat "$login/submit.rc")" = 0 ] || fail "submit-hosted.sh exited with $(cat "$login/submit.rc")"
id=$(sed -n 's/.*"optimisation":\([0-9][0-9]*\).*/\1/p' "$login/submit.out")
[ -n "$id" ] || fail "submit-hosted.sh printed no optimisation id: $(cat "$login/submit.out")"
grep -qx "$id" "$run/hosted-ids" || fail "optimisation $id is not listed in $run/hosted-ids"
read -r endpoint _ <"$run/endpoint"
status_of() { "$tcopt" status --optimisation "$id" --to "$endpoint" --keys "$run/keys"; }
submitted_state=$(status_of | sed -n 's/.*"state":"\([a-z]*\)".*/\1/p')
case "$submitted_state" in
  queued | running) ;;
  *) fail "optimisation $id was '$submitted_state' when submit-hosted.sh had returned" \
    "(expected queued or running: the test must kill the shell before the search ends)" ;;
esac
kill -KILL -- "-$login_pid" || fail "could not kill the login shell's session"
wait "$login_pid" 2>/dev/null || true
kill -0 "$login_pid" 2>/dev/null && fail "the login shell survived SIGKILL"
login_pid=""
echo "submit-hosted.sh returned optimisation $id ($submitted_state) in" \
  "$(($(date +%s) - t0)) s; its login shell killed"

"$tcopt" results --optimisation "$id" --out "$run/fetched" --wait-s 200 --to "$endpoint" \
  --keys "$run/keys" >"$login/results.out" 2>&1 ||
  fail "tcopt results of optimisation $id: $(cat "$login/results.out")"
final=$(status_of) || fail "no status of optimisation $id after its end"
state=$(sed -n 's/.*"state":"\([a-z]*\)".*/\1/p' <<<"$final")
evaluations=$(sed -n 's/.*"evaluations":\([0-9]*\).*/\1/p' <<<"$final")
starts=$(sed -n 's/.*"starts":\([0-9]*\).*/\1/p' <<<"$final")
[ "$state" = done ] || fail "optimisation $id ended $state: $final"
[ "$starts" = 1 ] || fail "optimisation $id was started $starts times (expected once): $final"
[ "$evaluations" -ge 3 ] && [ "$evaluations" -le 12 ] ||
  fail "optimisation $id took $evaluations evaluations (budget 12): $final"
for f in steps.csv optimum.json shapes.csv initial/summary.json optimum/summary.json; do
  [ -f "$run/fetched/$f" ] || fail "tcopt results fetched no $f"
done
steps=$(($(wc -l <"$run/fetched/steps.csv") - 1))
[ "$steps" -eq "$evaluations" ] ||
  fail "steps.csv has $steps rows for $evaluations evaluations"
wait_for_job "$job" 120
grep -q "all 1 hosted optimisation(s) ended" "$work/hosted.out" ||
  fail "the coordinator allocation did not end as idle"
grep -q "exited with 0" "$work/hosted.out" || fail "the coordinator allocation did not exit 0"
[ ! -e "$run/endpoint" ] || fail "the ended allocation left $run/endpoint behind"
echo "hosted optimisation $id (Slurm job $job): done after $evaluations evaluations with its" \
  "submitting shell killed, outputs fetched; the allocation ended idle; in" \
  "$(($(date +%s) - t0)) s"

ok_to_remove=1
echo "PASS in $(($(date +%s) - started)) s"

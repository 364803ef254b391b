#!/usr/bin/env bash
# From a login node: hands an optimisation to the coordinator of a running
# `tcopt-allocation.sbatch RUN_DIR serve` allocation, prints its id and exits. The
# coordinator runs the search to its end (and resumes it should the allocation be restarted
# on the same RUN_DIR); nothing of this script or its session needs to stay.
#
#   deploy/slurm/submit-hosted.sh RUN_DIR CASE.json [tcopt optimise options...]
#   e.g. deploy/slurm/submit-hosted.sh /shared/runs/h1 cases/paper-route.json
#   then: tcopt status --optimisation ID --to "$(cut -d' ' -f1 RUN_DIR/endpoint)" --keys RUN_DIR/keys
#         tcopt results --optimisation ID --out DIR --wait-s 86400 --to ... --keys RUN_DIR/keys
#
# Prints the coordinator's reply (one JSON line with "optimisation": ID) on stdout and appends
# the id to RUN_DIR/hosted-ids, the list the allocation waits for before it ends. The
# allocation may still be waiting in the queue: the script then waits for its endpoint file
# up to TCOPT_ENDPOINT_WAIT_S (default 300 s; 0: not at all) and fails, saying so, after.
# Environment: TCOPT_BIN (default tcopt on PATH), TCOPT_ENDPOINT_WAIT_S.
set -euo pipefail
usage="usage: submit-hosted.sh RUN_DIR CASE.json [tcopt optimise options...]"
run_dir=${1:?$usage}
case_file=${2:?$usage}
shift 2
tcopt=${TCOPT_BIN:-tcopt}
wait_s=${TCOPT_ENDPOINT_WAIT_S:-300}
[[ "$wait_s" =~ ^[0-9]+$ ]] || {
  echo "submit-hosted: TCOPT_ENDPOINT_WAIT_S: '$wait_s' is not a whole number of seconds" >&2
  exit 2
}
[ -f "$case_file" ] || { echo "submit-hosted: CASE: no file $case_file" >&2; exit 2; }
for option in "$@"; do
  case "$option" in
    --to | --to=* | --keys | --keys=* | --out | --out=* | --detach)
      echo "submit-hosted: $option: given by this script (the coordinator's endpoint and" \
        "keys from RUN_DIR; the outputs go to the coordinator's store)" >&2
      exit 2
      ;;
  esac
done

# RUN_DIR/endpoint: "ENDPOINT SLURM_JOB_ID", written by the allocation once its coordinator
# answers and removed when it ends.
deadline=$(($(date +%s) + wait_s))
until [ -s "$run_dir/endpoint" ]; do
  if [ "$(date +%s)" -ge "$deadline" ]; then
    echo "submit-hosted: no coordinator serves $run_dir (no $run_dir/endpoint after" \
      "${wait_s} s): start one with 'sbatch ... deploy/slurm/tcopt-allocation.sbatch" \
      "$run_dir serve' and check it with squeue" >&2
    exit 1
  fi
  sleep 1
done
read -r endpoint job <"$run_dir/endpoint"
if command -v squeue >/dev/null && [ "${job:-0}" != 0 ]; then
  # A file left by an allocation that was killed (no trap ran) names a coordinator that is gone.
  state=$(squeue -h -j "$job" -o %T 2>/dev/null || true)
  [ "$state" = RUNNING ] || {
    echo "submit-hosted: $run_dir/endpoint names Slurm job $job, which is" \
      "${state:-no longer in the queue}: start a new allocation on $run_dir" >&2
    exit 1
  }
fi

reply=$("$tcopt" optimise "$case_file" --to "$endpoint" --keys "$run_dir/keys" --detach "$@")
id=$(sed -n 's/.*"optimisation":\([0-9][0-9]*\).*/\1/p' <<<"$reply")
[ -n "$id" ] || { echo "submit-hosted: unexpected reply: $reply" >&2; exit 1; }
# Listed even when the reply says the submission was a repeat ("created":false): the
# allocation waits for it either way.
echo "$id" >>"$run_dir/hosted-ids"
echo "$reply"

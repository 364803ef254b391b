#!/usr/bin/env bash
# Set-up command (1): installs the dependencies, builds, and runs the main job on its
# embedded default: the seed paper's route (cases/paper-route.json) into out/paper-route/:
# its geometry and criteria, then the optimisation of its transition curve (parallel_powell,
# batches of two trial points or one per worker, on QF7, i_lim = 100, two local workers) with the
# simulations of the initial and optimum curves.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --for run
bash scripts/build.sh --tcopt
build/bin/tcopt curve cases/paper-route.json --out out/paper-route
# Every evaluation is one simulation of the route (README, docs/optimiser.md); the result is
# compared with the route's best known optimum (tests/data/best-known-optima.json).
build/bin/tcopt optimise cases/paper-route.json --out out/paper-route \
  --best-known tests/data/best-known-optima.json
echo "results in out/paper-route/"

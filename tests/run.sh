#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release), runs every CTest test, then
# the deployment tests with real containers (SKIPPED without a Docker engine;
# PUMATUNE_DEPLOY_TESTS=0 leaves them out). Prints when each phase ended, in s from the start.
#   bash tests/run.sh [extra ctest arguments]
# The phases run one after the other: the image's build beside the host build took longer than
# the two in turn on 2 cores, and the swarm tests' `docker swarm leave` cut the compose tests'
# new workers off when the two ran side by side.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
t0=$(date +%s)
stamp() { echo "tests/run.sh: $1 at $(($(date +%s) - t0)) s"; }
bash deploy/deps.sh
stamp "dependencies installed"
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
stamp "built"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
stamp "CTest passed"
if [ "${PUMATUNE_DEPLOY_TESTS:-1}" != 0 ]; then
  bash tests/deploy/run.sh
  stamp "compose tests done"
  bash tests/deploy/swarm.sh
  stamp "swarm tests done"
fi

#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release), runs every CTest test.
#   bash tests/run.sh [extra ctest arguments]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash deploy/deps.sh
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
# The deployment tests with real containers (SKIPPED without a Docker engine; PUMATUNE_DEPLOY_TESTS=0
# leaves them out).
if [ "${PUMATUNE_DEPLOY_TESTS:-1}" != 0 ]; then bash tests/deploy/run.sh; fi
if [ "${PUMATUNE_DEPLOY_TESTS:-1}" != 0 ]; then bash tests/deploy/swarm.sh; fi

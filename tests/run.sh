#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release), runs every CTest test, then
# the deployment tests with real containers.
#   bash tests/run.sh [extra ctest arguments]
# Where the time goes (CONTRIBUTING.md, "Building and testing"): the host build, the image's build
# beside it (its downloads and its compile overlap the host's), CTest, then the compose and the
# swarm tests side by side.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash deploy/deps.sh
jobs=$(nproc)
stamp() { echo "tests/run.sh: $1 at $(($(date +%s) - t0)) s"; }
t0=$(date +%s)

# The deployment tests (SKIPPED without a Docker engine; PUMATUNE_DEPLOY_TESTS=0 leaves them out)
# build the image deploy/Dockerfile makes, as users do; started here, it is built by the time
# they run, and their own `docker build` finds every layer cached. A failure here is theirs to
# report.
deploy=0
if [ "${PUMATUNE_DEPLOY_TESTS:-1}" != 0 ] && docker info >/dev/null 2>&1; then deploy=1; fi
image_log=$(mktemp)
image_pid=""
if [ "$deploy" = 1 ]; then
  (bash deploy/build-base-image.sh && docker build -q -f deploy/Dockerfile -t pumatune:local .) \
    >"$image_log" 2>&1 &
  image_pid=$!
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$jobs"
stamp "built"
if [ -n "$image_pid" ]; then
  wait "$image_pid" || { echo "tests/run.sh: the image did not build beside the host:"; tail -n 20 "$image_log"; }
  stamp "image built"
fi
rm -f "$image_log"
ctest --test-dir build --output-on-failure -j"$jobs" "$@"
stamp "CTest passed"

if [ "${PUMATUNE_DEPLOY_TESTS:-1}" != 0 ]; then
  # Compose and swarm side by side: each has its own project, stack, ports and networks, and
  # spends most of its time waiting on containers.
  compose_out=$(mktemp)
  swarm_out=$(mktemp)
  bash tests/deploy/run.sh >"$compose_out" 2>&1 &
  compose_pid=$!
  bash tests/deploy/swarm.sh >"$swarm_out" 2>&1 &
  swarm_pid=$!
  status=0
  wait "$compose_pid" || status=1
  wait "$swarm_pid" || status=1
  cat "$compose_out" "$swarm_out"
  rm -f "$compose_out" "$swarm_out"
  stamp "deployment tests done"
  exit "$status"
fi

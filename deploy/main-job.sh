#!/usr/bin/env bash
# The main job: installs what is missing, builds, starts a coordinator (SQLite file under data/)
# and two local workers, tunes the default job (preset `default`: step, sinusoid and disturbance
# under Table 4 with and without a 2.5 kg payload, the torque and overshoot requirements; one
# CMA-ES island, 4,000 evaluations and a pattern-search polish of 1,000) while watching it, prints
# the best run by run, its validation and its gains, and stops what it started. `--preset paper`
# runs the paper's job instead.
#   bash deploy/main-job.sh [--seed N] [--preset paper]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash deploy/deps.sh --build  # the test suite's tools (Chromium, promtool, pagmo2, ...) are not needed
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target pumatune pumatune-coordinator pumatune-worker >/dev/null

bin=build
data=data
mkdir -p "$data"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap cleanup EXIT

"$bin/server/service/pumatune-coordinator" --listen 127.0.0.1:0 --worker-listen 127.0.0.1:0 \
  --db "$data/pumatune.db" >"$data/coordinator.out" 2>"$data/coordinator.log" &
pids+=($!)
for _ in $(seq 100); do
  grep -q '^listening' "$data/coordinator.out" 2>/dev/null && break
  sleep 0.1
done
line=$(grep '^listening' "$data/coordinator.out") || {
  cat "$data/coordinator.log" >&2
  exit 1
}
clients=$(sed -n 's/.*clients=\([^ ]*\).*/\1/p' <<<"$line")
workers=$(sed -n 's/.*workers=\([^ ]*\).*/\1/p' <<<"$line")
echo "coordinator: clients on $clients, workers on $workers, history in $data/pumatune.db"

for i in 1 2; do
  "$bin/worker/pumatune-worker" --coordinator "$workers" --threads 1 --name "local-$i" \
    2>"$data/worker-$i.log" &
  pids+=($!)
done

export PUMATUNE_ADDR=$clients
preset=(--preset default)
for arg in "$@"; do [[ $arg == --preset* ]] && preset=(); done
job=$("$bin/client/pumatune" submit "${preset[@]}" "$@")
"$bin/client/pumatune" watch "$job"
"$bin/client/pumatune" show "$job"
"$bin/client/pumatune" validate "$job"
"$bin/client/pumatune" best "$job"

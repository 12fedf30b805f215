#!/usr/bin/env bash
# The main job: installs what is missing, builds, and simulates the paper's step scenario with the
# hand-set gains that ship with the project, printing the fitness J and the diagnostics.
#   bash deploy/main-job.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash deploy/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target pumatune >/dev/null
./build/client/pumatune simulate --gains client/examples/hand-tuned.json --scenario step

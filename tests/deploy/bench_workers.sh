#!/usr/bin/env bash
# Wall time of the paper preset (all its generations) with 1, 2 and 4 worker containers of one
# thread each: for each count, a fresh compose project comes up, the job is submitted from the host
# CLI and watched to its end, and the project is removed with its volume.
#   bash tests/deploy/bench_workers.sh [COUNTS...]    (default: 1 2 4; needs the image pumatune:local,
#                                                     e.g. from tests/deploy/run.sh, and build/)
# Environment: PUMATUNE_BENCH_SEED (default 7), PUMATUNE_BENCH_GENERATIONS (default: the preset's),
# PUMATUNE_COMPOSE (default docker-compose, else `docker compose`).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
counts=("$@")
[ ${#counts[@]} -gt 0 ] || counts=(1 2 4)
seed=${PUMATUNE_BENCH_SEED:-7}
cli=$root/build/client/pumatune
if [ -n "${PUMATUNE_COMPOSE:-}" ]; then
  read -r -a compose_cmd <<<"$PUMATUNE_COMPOSE"
elif command -v docker-compose >/dev/null 2>&1; then
  compose_cmd=(docker-compose)
else
  compose_cmd=(docker compose)
fi
project=pumatune-bench-$$
tmp=$(mktemp -d "${TMPDIR:-/tmp}/pumatune-bench.XXXXXX")
compose() { "${compose_cmd[@]}" -f deploy/docker-compose.yml -p "$project" --env-file "$tmp/env" "$@"; }
cleanup() { compose down -v -t 5 >/dev/null 2>&1 || true; rm -rf "$tmp"; }
trap cleanup EXIT

port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
wport=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
token=bench-$RANDOM$RANDOM
cat >"$tmp/env" <<EOF
PUMATUNE_TOKEN=$token
PUMATUNE_IMAGE=pumatune:local
PUMATUNE_CLIENT_PORT=127.0.0.1:$port
PUMATUNE_WORKER_PORT=127.0.0.1:$wport
PUMATUNE_WORKER_THREADS=1
EOF
export PUMATUNE_ADDR=127.0.0.1:$port PUMATUNE_TOKEN=$token
extra=()
[ -z "${PUMATUNE_BENCH_GENERATIONS:-}" ] || extra=(--generations "$PUMATUNE_BENCH_GENERATIONS")

echo "workers  wall_s  best (paper preset, seed $seed, $(nproc) cores)"
for n in "${counts[@]}"; do
  compose up -d --scale worker="$n" >/dev/null 2>&1
  end=$(($(date +%s) + 90))
  until "$cli" health >/dev/null 2>&1 &&
    [ "$(docker ps -q --filter "label=com.docker.compose.project=$project" \
      --filter label=com.docker.compose.service=worker --filter health=healthy | wc -l)" -ge "$n" ]; do
    [ "$(date +%s)" -lt "$end" ] || { echo "$n workers did not come up" >&2; exit 1; }
    sleep 0.5
  done
  start=$(date +%s%N)
  job=$("$cli" submit --preset paper --seed "$seed" "${extra[@]}" --name "bench-$n")
  timeout 900 "$cli" watch "$job" >/dev/null
  stop=$(date +%s%N)
  best=$("$cli" best "$job" | head -n 1 | sed 's/^job [0-9]*: //')
  ms=$(((stop - start) / 1000000))
  printf '%7d  %3d.%d  %s\n' "$n" $((ms / 1000)) $((ms % 1000 / 100)) "$best"
  compose down -v -t 5 >/dev/null 2>&1
done

#!/usr/bin/env bash
# The cost of result verification (issue 15): runs a preset job (paper by default) on a local
# coordinator with 3 one-thread workers under each policy, and prints per policy the job's
# evaluations, the evaluations the workers performed (OK attempts: results used, replicas and
# re-evaluations) and the extra in %, with the best fitness, which must not depend on the policy.
#   bash tests/bench/verify_cost.sh [--preset paper|default] [--seed N]   (after a build in build/)
set -euo pipefail
preset=paper seed=1
while [ $# -gt 0 ]; do
  case "$1" in
  --preset) preset=$2 shift 2 ;;
  --seed) seed=$2 shift 2 ;;
  *) echo "usage: $0 [--preset paper|default] [--seed N]" >&2 && exit 2 ;;
  esac
done
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$root/build
tmp=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$tmp"
}
trap cleanup EXIT

printf '%-8s %12s %12s %8s  %s\n' policy evaluations performed extra "best fitness"
for policy in none elites all; do
  db=$tmp/$policy.db
  "$bin/server/service/pumatune-coordinator" --listen 127.0.0.1:0 --worker-listen 127.0.0.1:0 \
    --db "$db" >"$tmp/$policy.out" 2>"$tmp/$policy.log" &
  coordinator=$!
  pids+=("$coordinator")
  until grep -q '^listening' "$tmp/$policy.out" 2>/dev/null; do sleep 0.1; done
  line=$(grep '^listening' "$tmp/$policy.out")
  clients=$(sed -n 's/.*clients=\([^ ]*\).*/\1/p' <<<"$line")
  workers=$(sed -n 's/.*workers=\([^ ]*\).*/\1/p' <<<"$line")
  for i in 1 2 3; do
    "$bin/worker/pumatune-worker" --coordinator "$workers" --threads 1 --name "$policy-$i" \
      2>"$tmp/$policy-worker-$i.log" &
    pids+=($!)
  done
  "$bin/client/pumatune" submit --addr "$clients" --preset "$preset" --seed "$seed" \
    --verify "$policy" --watch >/dev/null
  best=$("$bin/client/pumatune" best 1 --addr "$clients" | sed -n 's/.*best fitness \([^ ;]*\).*/\1/p')
  kill -TERM "$coordinator"
  wait "$coordinator" 2>/dev/null || true
  sqlite3 -separator ' ' "$db" "SELECT printf('%-8s %12d %12d %7.1f%%  ', '$policy', e, p,
      100.0 * (p - e) / e) FROM (SELECT (SELECT SUM(evaluations) FROM generations) AS e,
      (SELECT COUNT(*) FROM evaluation_attempts WHERE outcome = 'OK') AS p)" | tr -d '\n'
  echo "$best"
done

# What tests/deploy/run.sh (compose) and tests/deploy/swarm.sh (stack) share; sourced by them
# after they set `suite` (the prefix of their log and summary lines), `cli`, `tmp`, `token`, `seed`,
# `generations` and `local_pids`, and define `sql` (a query of the coordinator's store in its
# container). The coordinator's reference result is the one job both compare with.

passed=0
failed=0
skipped=0
failures=()
log() { printf '%s %s: %s\n' "$(date +%H:%M:%S)" "$suite" "$*" >&2; }
pass() { passed=$((passed + 1)); echo "PASS $1${2:+: $2}"; }
fail() { failed=$((failed + 1)); failures+=("$1"); echo "FAIL $1${2:+: $2}"; }
summary() { echo "$suite: $passed passed, $failed failed$([ "$skipped" -gt 0 ] && echo ", $skipped skipped")"; }

free_port() { python3 -c 'import socket,sys; s=socket.socket(); s.bind((sys.argv[1], 0)); print(s.getsockname()[1])' "$1"; }

# Runs "$@" every 0.5 s until it succeeds, returns 77 (never will), or $1 seconds pass.
wait_for() {
  local limit=$1 end
  shift
  end=$(($(date +%s) + limit))
  until "$@" >/dev/null 2>&1; do
    [ $? -ne 77 ] || return 1 # the probe says it will never succeed
    [ "$(date +%s)" -lt "$end" ] || return 1
    sleep 0.5
  done
}

job_state() { sql "SELECT state FROM jobs WHERE id = $1;"; }

job_generation() { sql "SELECT COALESCE(MAX(generation), -1) FROM generations WHERE job_id = $1;"; }

generation_at_least() { [ "$(job_generation "$1")" -ge "$2" ] 2>/dev/null; }

hostname_of() { docker inspect -f '{{.Config.Hostname}}' "$1"; }

# Attempts of job $1 served by the worker named $2 (worker ids are wN-NAME, NAME hostname:pid).
attempts_by() {
  sql "SELECT COUNT(*) FROM evaluation_attempts WHERE job_id = $1 AND outcome = 'OK' AND
       worker_id IN (SELECT id FROM workers WHERE id LIKE 'w%-$2%');"
}

# The job's result as the host CLI prints it, without the job id; and the stored genome, bit-exact.
result_of() {
  "$cli" best "$1" | sed 's/^job [0-9]*: //'
  sql "SELECT printf('%.17g', fitness), hex(genome) FROM individuals WHERE job_id = $1
       ORDER BY fitness, generation, island, slot LIMIT 1;"
}

# Waits (bounded) until job $1 is SUCCEEDED; the watch stream may break while the coordinator
# restarts, so the state is read from the store.
wait_job() {
  local job=$1 limit=${2:-300} end state
  end=$(($(date +%s) + limit))
  while [ "$(date +%s)" -lt "$end" ]; do
    state=$(job_state "$job")
    case "$state" in
      SUCCEEDED) return 0 ;;
      FAILED | CANCELLED) echo "job $job $state" >&2; return 1 ;;
    esac
    sleep 1
  done
  echo "job $job still ${state:-unknown} after ${limit}s" >&2
  return 1
}

submit() { "$cli" submit --preset paper --seed "$seed" --generations "$generations" --name "$1"; }

same_result() { # NAME JOB
  local got
  got=$(result_of "$2")
  if [ -n "$got" ] && [ "$got" = "$reference" ]; then
    return 0
  fi
  echo "$1: result differs from the local run" >&2
  diff <(echo "$reference") <(echo "$got") | head -n 12 >&2
  return 1
}

# The test `reference`: the paper-preset job of `seed` and `generations` on this machine, with a
# coordinator and 2 workers from build/, in $tmp/local. Sets `reference` to its result_of (or
# "none"); every deployed job is compared with it (same_result).
run_reference() {
  log "reference: local coordinator and 2 workers, paper preset, $generations generations, seed $seed"
  local t0 line local_clients local_workers i job pid
  t0=$(date +%s)
  mkdir -p "$tmp/local"
  build/server/service/pumatune-coordinator --listen 127.0.0.1:0 --worker-listen 127.0.0.1:0 \
    --token "$token" --db "$tmp/local/pumatune.db" >"$tmp/local/coordinator.out" \
    2>"$tmp/local/coordinator.log" &
  local_pids+=($!)
  listening() { grep -q '^listening' "$tmp/local/coordinator.out" 2>/dev/null || return 1; }
  if wait_for 20 listening; then
    line=$(grep '^listening' "$tmp/local/coordinator.out")
    local_clients=$(sed -n 's/.*clients=\([^ ]*\).*/\1/p' <<<"$line")
    local_workers=$(sed -n 's/.*workers=\([^ ]*\).*/\1/p' <<<"$line")
    for i in 1 2; do
      build/worker/pumatune-worker --coordinator "$local_workers" --token "$token" --threads 1 \
        --name "local-$i" 2>"$tmp/local/worker-$i.log" &
      local_pids+=($!)
    done
    if job=$(PUMATUNE_ADDR=$local_clients submit reference) &&
      PUMATUNE_ADDR=$local_clients timeout 300 "$cli" watch "$job" >"$tmp/local/watch.out" 2>&1; then
      reference=$(
        PUMATUNE_ADDR=$local_clients "$cli" best "$job" | sed 's/^job [0-9]*: //'
        sqlite3 -batch -noheader "$tmp/local/pumatune.db" "SELECT printf('%.17g', fitness),
          hex(genome) FROM individuals WHERE job_id = $job ORDER BY fitness, generation, island,
          slot LIMIT 1;"
      )
      pass reference "$(head -n 1 <<<"$reference") in $(($(date +%s) - t0)) s"
    else
      fail reference "local job did not complete"
      tail -n 20 "$tmp/local/"*.log
    fi
  else
    fail reference "local coordinator did not start"
    cat "$tmp/local/coordinator.log"
  fi
  for pid in "${local_pids[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${local_pids[@]}"; do wait "$pid" 2>/dev/null; done
  local_pids=()
  reference=${reference:-none}
}

# The test scale_1_to_4, once job $1 runs with its only worker $3 paused and 3 new worker
# containers $2 are up: they connect, the old one goes on, each new one serves attempts of the job,
# and it ends with the reference result.
check_scale_up() { # JOB NEW OLD
  local job_d=$1 new=$2 old=$3 served c
  connected() {
    local c
    for c in $new; do
      [ "$(sql "SELECT COUNT(*) FROM workers WHERE id LIKE '%-$(hostname_of "$c"):%'")" -gt 0 ] || return 1
    done
  }
  wait_for 120 connected || log "the new workers did not all connect"
  docker unpause $old >/dev/null
  log "4 workers up at generation $(job_generation "$job_d")"
  got_work() {
    local c
    case "$(job_state "$job_d")" in SUCCEEDED | FAILED | CANCELLED) return 77 ;; esac
    for c in $new; do
      [ "$(attempts_by "$job_d" "$(hostname_of "$c"):")" -gt 0 ] 2>/dev/null || return 1
    done
  }
  served=""
  if [ "$(wc -w <<<"$new")" -eq 3 ] && wait_for 120 got_work; then
    for c in $new; do served+=" $(hostname_of "$c")=$(attempts_by "$job_d" "$(hostname_of "$c"):")"; done
  fi
  if [ -n "$served" ] && wait_job "$job_d" && same_result scale_1_to_4 "$job_d"; then
    pass scale_1_to_4 "job $job_d, evaluations by the new workers:$served; identical result, in $(($(date +%s) - t0)) s"
  else
    fail scale_1_to_4 "job $job_d (new workers: $(echo $new))"
  fi
}

# Sourced by deploy/bench/<name>.sh: what their alternated runs of the bench voyage share.
# The caller sets repo, bin, domain, steps and work (empty: a new temporary directory) and
# defines die(); pids lists the processes to stop on exit.
source "$repo/deploy/launch/roles.sh"
source "$repo/deploy/launch/shm.sh"
source "$repo/deploy/launch/proc.sh"

# bench_prepare NAME: the work directory, the clean-up on exit (our processes, our
# shared-memory files), the voyage cut to $steps steps in $scenario, and gyro-sim's tables
# of it in $work/reference.
bench_prepare() {
  work="${work:-$(mktemp -d "/tmp/gyro-bench-$1.XXXXXX")}"
  mkdir -p "$work"
  shm_file="$work/shm-files"
  : > "$shm_file"
  pids=()
  trap bench_cleanup EXIT
  scenario="$work/voyage-$steps.yaml"
  python3 "$repo/tests/bench/bench_report.py" scenario "$repo/tests/bench/scenarios/voyage-3h.yaml" "$steps" "$scenario"
  "$bin/gyro-sim" "$scenario" --out "$work/reference" > "$work/reference.log" 2>&1 ||
    die "gyro-sim failed: $(cat "$work/reference.log")"
}

bench_cleanup() {
  local p left
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  left="$(shm_leftovers "$shm_file" "$domain" | sort -u)"
  [ -z "$left" ] || rm -f $left
}

# bench_clear_domain: before a run, while none of ours runs: the port files the last one
# left go, as with run.sh.
bench_clear_domain() {
  local stale
  stale="$(shm_leftovers "$shm_file" "$domain")"
  [ -z "$stale" ] || rm -f $stale
}

# bench_loop DIR RUN_ID [NAME=VALUE...]: the four services through their launch scripts
# (with those variables set), the plant's step clock in DIR/step-times.txt, logs in
# DIR/logs; a domain cleared first unless a process of ours runs already. 0 if every service
# exited 0, else 1 (the failed one named on stderr).
bench_loop() {
  local dir="$1" run_id="$2" s c rc=0
  shift 2
  local -A pid=()
  [ ${#pids[@]} -gt 0 ] || bench_clear_domain
  for s in "${GYROCOSIM_ROLES[@]}"; do
    local extra=()
    [ "$s" = logger ] && extra=(--out "$dir/run")
    env "$@" GYROCOSIM_STEP_TIMES="$dir/step-times.txt" \
      "$repo/deploy/launch/$s.sh" "$scenario" --domain "$domain" --run-id "$run_id" "${extra[@]}" \
      > "$dir/logs/$s.log" 2>&1 &
    pid[$s]=$!
    pids+=($!)
  done
  sleep 0.5
  shm_track "$shm_file" "${pid[@]}"
  for s in "${GYROCOSIM_ROLES[@]}"; do
    c=0
    wait "${pid[$s]}" || c=$?
    [ "$c" -eq 0 ] || { echo "$s exited $c ($dir)" >&2; rc=1; }
  done
  return "$rc"
}

# bench_result DIR NAME: the run's tables equal gyro-sim's (else die naming NAME), its step
# times summed up in DIR.steps.json; the bulky files removed.
bench_result() {
  local dir="$1" f
  for f in truth measurements torques vehicle; do
    cmp -s "$work/reference/$f.csv" "$dir/run/$f.csv" || die "$2: $f.csv differs from gyro-sim's ($dir)"
  done
  python3 "$repo/tests/bench/bench_report.py" step-times "$dir/step-times.txt" "gyro-plant GYROCOSIM_STEP_TIMES" \
    "$dir.steps.json"
  rm -rf "$dir/run"/*.csv "$dir/run/run.h5" "$dir/step-times.txt"
}

# bench_p50 DIR: the run's step p50 in us, rounded.
bench_p50() {
  python3 -c 'import json,sys; print(round(json.load(open(sys.argv[1]))["p50_us"],1))' "$1.steps.json"
}

# new_bench_run_id: a random 64-bit run id.
new_bench_run_id() { od -An -N8 -tu8 /dev/urandom | tr -d ' '; }

#!/usr/bin/env bash
# The performance benchmark (issue 6), in one run on this machine:
#   deploy/bench.sh [--steps N] [--out FILE] [--quick] [--domain D] [--rtt-samples M]
#  1. the transport's limit: a Fast DDS ping-pong (gyro-bench-pingpong) between two
#     processes with the services' XML profile, types and waiting scheme (domain D);
#  2. the in-process kernels with Google Benchmark (gyro-bench-kernels): the plant's
#     advance() per step, the law's torques() per call, CSV formatting and writing;
#  3. the distributed co-simulation of tests/bench/scenarios/voyage-3h.yaml (N steps at
#     dt = 0.1 s, default 108,000) started through deploy/launch/<service>.sh (domain
#     D + 1), each service under gyro-bench-rusage (CPU time, peak RSS); its files are
#     compared with gyro-sim's. The time per lockstep step comes from the plant: its
#     GYROCOSIM_STEP_TIMES file if it writes one, else a perf uprobe on the CVode call it
#     makes once per step (a second run; needs root and perf), else only wall / steps;
#  4. gyro-sim on the same scenario and on deploy/scenarios/default.yaml (median of
#     several runs), and on 10^4, 10^5, 10^6 steps (time and peak RSS: linear, flat);
#  5. the distributed co-simulation on 10^4, 10^5, 10^6 steps (wall time and each
#     service's peak RSS: linear, flat), and what security costs: deploy/bench/security.sh
#     (the step p50 plain and with each governance variant, alternated, 3 x 20,000 steps;
#     --quick: plain and the chosen one, 2,000 steps);
#     then the plant's step p50 with one gyro-tap attached against none, in alternated
#     pairs of runs (30,000 steps; --quick 3,000): what an observer costs the loop;
#     and the same for run.h5: CSV only against CSV + run.h5 (the logger's rows per
#     CPU-second and the file's size too).
#     Every run's files are compared with gyro-sim's.
#  6. (not with --quick; GYROCOSIM_BENCH_EXTRA=0 skips it) the other deploy/bench/<name>.sh
#     that exist (campaign throughput --quick, monitor overhead): their JSON in bench.json's
#     "extra", by name.
# The timed run's step histogram goes beside FILE as step-histogram.png.
# Prints a table and writes FILE (default build/bench/bench.json; the work files go
# beside it, in bench-work/). --quick: 10,000 steps, 2,000 round trips, short kernel
# runs, 10^3..10^5 steps scaling (10^3, 10^4 distributed), 2,000 secure steps, for CI
# (about a minute).
# GYROCOSIM_BIN_DIR=dir uses the programs there and skips the build (else: build/, Release).
# GYROCOSIM_BENCH_NO_PROBE=1 skips the uprobe run (then only wall / steps per step).
# Leaves no process, no perf probe and no Fast DDS shared-memory file behind.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
source "$here/launch/roles.sh"
bench_src="$repo/tests/bench"
base_scenario="$bench_src/scenarios/voyage-3h.yaml"
report="$bench_src/bench_report.py"

die() { echo "bench.sh: $*" >&2; exit 1; }
usage() {
  echo "usage: deploy/bench.sh [--steps N] [--out FILE] [--quick] [--domain D] [--rtt-samples M]" >&2
  exit 1
}

steps="" out="" quick=0 domain=140 rtt_samples=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) [ $# -ge 2 ] || usage; steps="$2"; shift 2 ;;
    --out) [ $# -ge 2 ] || usage; out="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --domain) [ $# -ge 2 ] || usage; domain="$2"; shift 2 ;;
    --rtt-samples) [ $# -ge 2 ] || usage; rtt_samples="$2"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "bench.sh: unknown argument $1" >&2; usage ;;
  esac
done
if [ "$quick" = 1 ]; then
  steps="${steps:-10000}" rtt_samples="${rtt_samples:-2000}" rtt_warmup=500
  kernel_args=(--benchmark_min_time=0.02 --benchmark_repetitions=1)
  local_repeats=1 scaling=(1000 10000 100000) cosim_scaling=(1000 10000) secure_steps=2000
  tap_pairs=3 tap_steps=3000 h5_pairs=3 h5_steps=3000
else
  steps="${steps:-108000}" rtt_samples="${rtt_samples:-20000}" rtt_warmup=2000
  kernel_args=(--benchmark_min_time=0.3 --benchmark_repetitions=5 --benchmark_report_aggregates_only=true)
  local_repeats=5 scaling=(10000 100000 1000000) cosim_scaling=(10000 100000 1000000) secure_steps=20000
  tap_pairs=3 tap_steps=30000 h5_pairs=3 h5_steps=30000
fi
[[ "$steps" =~ ^[0-9]+$ ]] && [ "$steps" -ge 100 ] || die "--steps $steps: expected an integer >= 100"
[[ "$rtt_samples" =~ ^[0-9]+$ ]] && [ "$rtt_samples" -ge 10 ] || die "--rtt-samples $rtt_samples: expected an integer >= 10"
[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 231 ] || die "--domain $domain: expected an integer in [0, 231] (uses D and D + 1)"
ping_domain="$domain" cosim_domain=$((domain + 1))

"$here/setup.sh"

# --- build -----------------------------------------------------------------------------
targets=(gyro-sim "${GYROCOSIM_ROLES[@]/#/gyro-}"
         gyro-tap gyro-bench-pingpong gyro-bench-rusage gyro-bench-kernels)
if [ -n "${GYROCOSIM_BIN_DIR:-}" ]; then
  bin="$(cd "$GYROCOSIM_BIN_DIR" && pwd)"
  default_out="$(dirname "$bin")/bench/bench.json"
else
  build="$repo/build"
  bin="$build/bin"
  default_out="$build/bench/bench.json"
  mkdir -p "$build"
  echo "bench.sh: building in $build (log: $build/bench-build.log)"
  if ! { [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release; } \
         > "$build/bench-build.log" 2>&1 ||
     ! cmake --build "$build" -j2 --target "${targets[@]}" >> "$build/bench-build.log" 2>&1; then
    tail -n 30 "$build/bench-build.log" >&2
    die "the build failed (see $build/bench-build.log)"
  fi
fi
for t in "${targets[@]}"; do
  [ -x "$bin/$t" ] || die "$bin/$t not found (gyro-bench-kernels needs Google Benchmark: libbenchmark-dev)"
done
export GYROCOSIM_BIN_DIR="$bin" GYROCOSIM_PROFILE=local
profile="$repo/deploy/profiles/local.xml"

out="${out:-$default_out}"
mkdir -p "$(dirname "$out")"
out="$(cd "$(dirname "$out")" && pwd)/$(basename "$out")"
work="$(dirname "$out")/bench-work"
rm -rf "$work"
mkdir -p "$work"
log="$work/bench.log"

# --- clean-up: our processes, our perf probe, shared-memory files ------------------------
pids=()
probe=""
shm_track_file="$work/shm-files"
: > "$shm_track_file"
source "$here/launch/shm.sh"
source "$here/launch/proc.sh"   # log_tail

stop_pids() {
  local p t
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for t in $(seq 50); do
    local any=0
    for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && any=1; done
    [ "$any" = 0 ] && break
    sleep 0.1
  done
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  pids=()
}
# Records the /dev/shm files our programs use (the children of our rusage wrappers),
# so that clean-up touches only those (and the port files of our domains), never the
# files of another run on this machine.
track_shm() {
  local p children=()
  for p in "${pids[@]}"; do children+=($(pgrep -P "$p" 2>/dev/null || true)); done
  [ ${#children[@]} -eq 0 ] || shm_track "$shm_track_file" "${children[@]}"
}
# Our files that still exist and that nobody uses.
shm_ours_unused() {
  { shm_leftovers "$shm_track_file" "$ping_domain"; shm_leftovers "$shm_track_file" "$cosim_domain"; } | sort -u
}
# Before a run (none of ours running): the port files the last one left go, as with run.sh.
clear_domains() {
  local stale
  stale="$(shm_ours_unused)"
  [ -z "$stale" ] || rm -f $stale
}
cleanup() {
  local status=$?
  trap - EXIT INT TERM
  stop_pids
  [ -z "$probe" ] || perf probe -q -d "$probe" > /dev/null 2>&1 || true
  local left   # ours only: no `fastdds shm clean` (see run.sh's clean_shm)
  left="$(shm_ours_unused)"
  if [ -n "$left" ]; then
    echo "bench.sh: removing shared-memory files left behind: $left" >&2
    rm -f $left
  fi
  exit "$status"
}
trap cleanup EXIT
trap 'echo "bench.sh: interrupted" >&2; exit 130' INT TERM

# run_bg LOG CMD...: starts CMD in the background, remembers its pid in $last_pid.
run_bg() {
  local logfile="$1"
  shift
  "$@" > "$logfile" 2>&1 &
  last_pid=$!
  pids+=("$last_pid")
}
# wait_all TIMEOUT_S NAME=PID...: waits for every process; fails (and sets $why) naming
# the first that failed, or the timeout. Not in a subshell: `wait` needs the parent.
why=""
wait_all() {
  local timeout="$1" deadline entry name pid c failed=""
  shift
  why=""
  deadline=$((SECONDS + timeout))
  local -A done_code=()
  local tick=0
  while :; do
    # The programs open their segments at start-up: look often at first, then now and then.
    if [ "$tick" -lt 10 ] || [ $((tick % 10)) -eq 0 ]; then track_shm; fi
    tick=$((tick + 1))
    local running=0
    for entry in "$@"; do
      name="${entry%%=*}" pid="${entry#*=}"
      [ -n "${done_code[$name]:-}" ] && continue
      if kill -0 "$pid" 2>/dev/null && ! grep -q '^State:.Z' "/proc/$pid/status" 2>/dev/null; then
        running=1
        continue
      fi
      c=0
      wait "$pid" || c=$?
      done_code[$name]=$c
      [ "$c" -ne 0 ] && [ -z "$failed" ] && failed="$name (exit $c)"
    done
    [ -n "$failed" ] && { why="$failed"; return 1; }
    [ "$running" = 0 ] && return 0
    if [ "$SECONDS" -ge "$deadline" ]; then
      why="timeout after ${timeout} s"
      return 1
    fi
    sleep 0.2
  done
}

scenario="$work/bench-voyage-$steps.yaml"
python3 "$report" scenario "$base_scenario" "$steps" "$scenario"
commit="$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ -n "$(git -C "$repo" status --porcelain 2>/dev/null | head -n 1)" ]; then commit="$commit+dirty"; fi
python3 - "$work/meta.json" "$scenario" "$quick" "$commit" <<'PY'
import json, os, sys
load = open("/proc/loadavg").read().split()[:3]
json.dump({"scenario": os.path.basename(sys.argv[2]), "quick": sys.argv[3] == "1", "commit": sys.argv[4],
           "loadavg_at_start": [float(x) for x in load]}, open(sys.argv[1], "w"))
PY
echo "bench.sh: $steps steps, work files in $work (load average at start: $(cut -d' ' -f1-3 /proc/loadavg))"

# --- 1. the DDS ping-pong ----------------------------------------------------------------
# pingpong TAG WAIT: one ping-pong with that waiting scheme; the result in $work/TAG.json.
pingpong() {
  local tag="$1" wait="$2" pong_pid ping_pid
  local pp=(--domain "$ping_domain" --samples "$rtt_samples" --warmup "$rtt_warmup" --profile "$profile" --wait "$wait")
  run_bg "$work/$tag.pong.log" "$bin/gyro-bench-rusage" --out "$work/$tag.pong.rusage.json" -- \
    "$bin/gyro-bench-pingpong" --role pong "${pp[@]}"
  pong_pid=$last_pid
  run_bg "$work/$tag.ping.log" "$bin/gyro-bench-rusage" --out "$work/$tag.ping.rusage.json" -- \
    "$bin/gyro-bench-pingpong" --role ping "${pp[@]}" --out "$work/$tag.json"
  ping_pid=$last_pid
  if ! wait_all 300 ping="$ping_pid" pong="$pong_pid"; then
    tail -n 5 "$work/$tag.ping.log" "$work/$tag.pong.log" >&2
    die "the ping-pong ($wait) failed: $why"
  fi
  pids=()
  sed "s/^/  ($wait) /" "$work/$tag.ping.log"
}
echo "bench.sh: [1/5] Fast DDS ping-pong, $rtt_samples round trips (domain $ping_domain)"
# The limit, with the services' waiting scheme; then answering inside the middleware's
# callback, to show what the waiting scheme costs.
pingpong pingpong slice
pingpong pingpong-inline inline

# --- 2. the kernels --------------------------------------------------------------------
echo "bench.sh: [2/5] in-process kernels (Google Benchmark)"
"$bin/gyro-bench-kernels" "${kernel_args[@]}" --benchmark_out="$work/kernels.json" \
  --benchmark_out_format=json > "$work/kernels.log" 2>&1 || { cat "$work/kernels.log" >&2; die "gyro-bench-kernels failed"; }
grep -E '^BM_' "$work/kernels.log" | sed 's/^/  /'

# --- 3. the distributed co-simulation -----------------------------------------------------
# cosim_run TAG STEP_TIMES_FILE [PROBE_EVENT]: one distributed run into $work/TAG. The
# plant starts first so that perf can attach to it (-p; following it from its launch
# through fork and exec loses the uprobe now and then) before the handshake lets it step.
cosim_run() {
  local tag="$1" step_file="$2" event="${3:-}"
  local dir="$work/$tag" run_id s entries=() plant_pid="" i
  mkdir -p "$dir/logs"
  run_id="${cosim_run_id:-$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')}"
  local common=("${cosim_scenario:-$scenario}" --domain "$cosim_domain" --run-id "$run_id") order=(plant)
  [ ${#pids[@]} -gt 0 ] || clear_domains
  for s in "${GYROCOSIM_ROLES[@]}"; do [ "$s" = plant ] || order+=("$s"); done
  for s in "${order[@]}"; do
    local extra=()
    [ "$s" = logger ] && extra=(--out "$dir/run")
    run_bg "$dir/logs/$s.log" env GYROCOSIM_STEP_TIMES="$step_file" "${cosim_env[@]}" \
      "$bin/gyro-bench-rusage" --out "$dir/$s.rusage.json" -- "$here/launch/$s.sh" "${common[@]}" "${extra[@]}"
    entries+=("$s=$last_pid")
    if [ "$s" = plant ] && [ -n "$event" ]; then
      for i in $(seq 100); do
        plant_pid="$(pgrep -P "$last_pid" -x gyro-plant || true)"
        [ -n "$plant_pid" ] && break
        sleep 0.05
      done
      [ -n "$plant_pid" ] || { stop_pids; die "gyro-plant did not start (see $dir/logs/plant.log)"; }
      run_bg "$dir/logs/perf.log" perf record -q -m 1024 -e "$event" -o "$dir/plant.perf" -p "$plant_pid"
      entries+=("perf=$last_pid")
      sleep 0.5
    fi
  done
  # Generous: start-up plus 5 ms per step (this machine does about 0.3 ms).
  if ! wait_all $((120 + ${cosim_steps:-$steps} / 200)) "${entries[@]}"; then
    stop_pids
    for s in "${GYROCOSIM_ROLES[@]}"; do
      echo "--- $s:" >&2
      log_tail "$dir/logs/$s.log" 5 >&2
    done
    die "the distributed run ($tag) failed: $why"
  fi
  pids=()
}

cosim_env=()
echo "bench.sh: [3/5] distributed co-simulation, $steps steps (domain $cosim_domain)"
cosim_run cosim "$work/cosim/step-times.txt"
cp "$work/cosim/run/summary.json" "$work/cosim.summary.json"
for s in "${GYROCOSIM_ROLES[@]}"; do cp "$work/cosim/$s.rusage.json" "$work/cosim.$s.rusage.json"; done
python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(f\"  {s['steps']} steps in {s['wall_s']:.2f} s: {s['steps']/s['wall_s']:.0f} steps/s, real-time factor {s['real_time_factor']:.0f}\")" \
  "$work/cosim.summary.json"

if [ -s "$work/cosim/step-times.txt" ]; then
  python3 "$report" step-times "$work/cosim/step-times.txt" "gyro-plant GYROCOSIM_STEP_TIMES" "$work/cosim.steps.json"
elif [ -z "${GYROCOSIM_BENCH_NO_PROBE:-}" ] && [ "$(id -u)" = 0 ] && command -v perf > /dev/null 2>&1; then
  # The plant calls CVode exactly once per step: a uprobe on it timestamps every step.
  cvode_lib="$(ldd "$bin/gyro-plant" | awk '/libsundials_cvode/ {print $3}')"
  probe="gyrocosim_bench:step_$$"
  if [ -n "$cvode_lib" ] && perf probe -q -x "$cvode_lib" --add "gyrocosim_bench:step_$$=CVode" > "$work/probe.log" 2>&1; then
    echo "bench.sh:       per-step timing: a second run with a perf uprobe on CVode in gyro-plant"
    cosim_run cosim-probe "" "$probe"
    perf script -F time --ns -i "$work/cosim-probe/plant.perf" > "$work/cosim-probe/plant.times" 2> /dev/null
    python3 "$report" step-times "$work/cosim-probe/plant.times" \
      "perf uprobe on gyro-plant's CVode call, a second run (adds one trap per step)" "$work/cosim.steps.json"
    cp "$work/cosim-probe/run/summary.json" "$work/cosim-probe.summary.json"
    # What one uprobe hit costs here: gyro-sim (one CVode call per step too) with and
    # without the probe; reported beside the per-step figures, not subtracted from them.
    calib="$work/calib-10000.yaml"
    python3 "$report" scenario "$base_scenario" 10000 "$calib"
    for i in 1 2 3; do
      perf record -q -e "$probe" -o "$work/calib.perf" -- "$bin/gyro-sim" "$calib" --out "$work/calib.run" > /dev/null 2>&1 &&
        cp "$work/calib.run/summary.json" "$work/calib.probe.$i.summary.json" &&
        perf script -i "$work/calib.perf" 2> /dev/null | wc -l > "$work/calib.probe.$i.hits"
      "$bin/gyro-sim" "$calib" --out "$work/calib.run" > /dev/null 2>&1 &&
        cp "$work/calib.run/summary.json" "$work/calib.plain.$i.summary.json"
    done
    rm -rf "$work/calib.run" "$work/calib.perf"
    perf probe -q -d "$probe" > /dev/null 2>&1 || true
    probe=""
  else
    probe=""
    echo "bench.sh:       per-step timing unavailable (perf probe failed: $(tail -n 1 "$work/probe.log")): wall / steps only"
  fi
else
  echo "bench.sh:       per-step timing unavailable (gyro-plant writes no GYROCOSIM_STEP_TIMES; perf needs root;" \
       "GYROCOSIM_BENCH_NO_PROBE disables it): wall / steps only"
fi

# --- 4. gyro-sim ---------------------------------------------------------------------------
echo "bench.sh: [4/5] gyro-sim: same scenario, default.yaml, scaling ${scaling[*]} steps"
# local_run TAG SCENARIO: one gyro-sim run into $work/TAG (summary and rusage kept).
local_run() {
  local tag="$1" scen="$2"
  "$bin/gyro-bench-rusage" --out "$work/$tag.rusage.json" -- "$bin/gyro-sim" "$scen" --out "$work/$tag.run" \
    > "$work/$tag.log" 2>&1 || { cat "$work/$tag.log" >&2; die "gyro-sim failed on $scen"; }
  cp "$work/$tag.run/summary.json" "$work/$tag.summary.json"
}
local_run local.voyage.0 "$scenario"
equal=true
for f in truth measurements torques vehicle; do
  cmp -s "$work/local.voyage.0.run/$f.csv" "$work/cosim/run/$f.csv" || { equal=false; echo "bench.sh: $f.csv differs from gyro-sim's" >&2; }
done
echo "$equal" > "$work/cosim.equal.txt"
rm -rf "$work/cosim/run"/*.csv "$work/cosim-probe/run"/*.csv "$work/local.voyage.0.run"
for i in $(seq 1 $((local_repeats - 1))); do local_run "local.voyage.$i" "$scenario"; rm -rf "$work/local.voyage.$i.run"; done
if [ -r "$repo/deploy/scenarios/default.yaml" ]; then
  for i in $(seq 0 $((local_repeats - 1))); do
    local_run "local.default.$i" "$repo/deploy/scenarios/default.yaml"
    rm -rf "$work/local.default.$i.run"
  done
fi
for n in "${scaling[@]}"; do
  python3 "$report" scenario "$base_scenario" "$n" "$work/scaling-$n.yaml"
  local_run "scaling.$n" "$work/scaling-$n.yaml"
  rm -rf "$work/scaling.$n.run"
done

# --- 5. the distributed run's scaling, and what security costs --------------------------
# other_cosim TAG STEPS [ENV...]: a distributed run of STEPS steps of the bench scenario
# (environment ENV for the launch scripts); summary and the services' rusage kept as
# $work/TAG.*; its tables must equal gyro-sim's on the same scenario.
other_cosim() {
  local tag="$1" n="$2" s f
  shift 2
  cosim_scenario="$work/$tag.yaml" cosim_steps="$n" cosim_env=("$@")
  python3 "$report" scenario "$base_scenario" "$n" "$cosim_scenario"
  cosim_run "$tag" ""
  "$bin/gyro-sim" "$cosim_scenario" --out "$work/$tag.local" > "$work/$tag.local.log" 2>&1 ||
    die "gyro-sim failed on $cosim_scenario"
  for f in truth measurements torques vehicle; do
    cmp -s "$work/$tag.local/$f.csv" "$work/$tag/run/$f.csv" || die "$tag: $f.csv differs from gyro-sim's"
  done
  cp "$work/$tag/run/summary.json" "$work/$tag.summary.json"
  for s in "${GYROCOSIM_ROLES[@]}"; do cp "$work/$tag/$s.rusage.json" "$work/$tag.$s.rusage.json"; done
  rm -rf "$work/$tag/run"/*.csv "$work/$tag.local"
  cosim_scenario="" cosim_steps="" cosim_env=()
}
echo "bench.sh: [5/5] distributed scaling ${cosim_scaling[*]} steps; what security costs ($secure_steps steps)"
for n in "${cosim_scaling[@]}"; do other_cosim "cosim-scaling.$n" "$n"; done
security_args=(--steps "$secure_steps" --domain "$cosim_domain" --work "$work/security")
[ "$quick" = 1 ] && security_args+=(--reps 1 --variants plain,chosen)
"$here/bench/security.sh" "${security_args[@]}" > "$work/security.json" 2> "$work/security.log" ||
  { tail -n 20 "$work/security.log" >&2; die "deploy/bench/security.sh failed"; }
sed 's/^bench\/security.sh: /  /' "$work/security.log"
rm -rf "$work/security"

# tap_cosim TAG TAP: a run of $tap_steps steps timed by its plant; with TAP=1 a gyro-tap
# (deploy/launch/tap.sh, under gyro-bench-rusage) watches it from before the start to the
# logger's FINISHED, reporting once per second. Its files must equal gyro-sim's.
tap_cosim() {
  local tag="$1" with_tap="$2" tap_pid="" f
  cosim_scenario="$work/tap-bench.yaml" cosim_steps="$tap_steps"
  cosim_run_id="$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')"
  mkdir -p "$work/$tag"
  if [ "$with_tap" = 1 ]; then
    clear_domains
    run_bg "$work/$tag/tap.csv" "$bin/gyro-bench-rusage" --out "$work/$tag.tap.rusage.json" -- \
      "$here/launch/tap.sh" --domain "$cosim_domain" --run-id "$cosim_run_id" --csv
    tap_pid=$last_pid
  fi
  cosim_run "$tag" "$work/$tag/step-times.txt"
  if [ -n "$tap_pid" ]; then
    pids=("$tap_pid")
    wait_all 30 tap="$tap_pid" || { tail -n 5 "$work/$tag/tap.csv" >&2; die "gyro-tap ($tag) failed: $why"; }
    pids=()
    grep -q ",FINISHED,$tap_steps\$" "$work/$tag/tap.csv" ||
      die "$tag: gyro-tap did not watch the run to its end: $(tail -n 3 "$work/$tag/tap.csv")"
  fi
  for f in truth measurements torques vehicle; do
    cmp -s "$work/tap-bench.local/$f.csv" "$work/$tag/run/$f.csv" || die "$tag: $f.csv differs from gyro-sim's"
  done
  python3 "$report" step-times "$work/$tag/step-times.txt" "gyro-plant GYROCOSIM_STEP_TIMES" "$work/$tag.steps.json"
  rm -rf "$work/$tag/run"/*.csv "$work/$tag/step-times.txt"
  cosim_scenario="" cosim_steps="" cosim_run_id=""
}
echo "bench.sh:       $tap_pairs pairs of $tap_steps-step runs without and with one gyro-tap attached"
python3 "$report" scenario "$base_scenario" "$tap_steps" "$work/tap-bench.yaml"
"$bin/gyro-sim" "$work/tap-bench.yaml" --out "$work/tap-bench.local" > "$work/tap-bench.local.log" 2>&1 ||
  die "gyro-sim failed on $work/tap-bench.yaml"
# Alternated, and which comes first alternates too, so that a drift of the machine's
# speed during the pairs weighs on both alike.
for i in $(seq 1 "$tap_pairs"); do
  if [ $((i % 2)) = 1 ]; then order=(0 1); else order=(1 0); fi
  for t in "${order[@]}"; do
    if [ "$t" = 1 ]; then tap_cosim "tap-pair.$i.tap" 1; else tap_cosim "tap-pair.$i.notap" 0; fi
  done
done
rm -rf "$work/tap-bench.local"

# What run.h5 costs: alternated pairs of $h5_steps-step runs writing the CSVs only
# (output.formats [csv]) and CSV + run.h5 (the default), each timed by its plant; the logger's
# rows per CPU-second of its own (what it sustains on a core of its own) and run.h5's size.
h5_cosim() {
  local tag="$1" formats="$2" f
  cosim_scenario="$work/h5-bench.$formats.yaml" cosim_steps="$h5_steps"
  cosim_run "$tag" "$work/$tag/step-times.txt"
  for f in truth measurements torques vehicle; do
    cmp -s "$work/h5-bench.local/$f.csv" "$work/$tag/run/$f.csv" || die "$tag: $f.csv differs from gyro-sim's"
  done
  python3 "$report" step-times "$work/$tag/step-times.txt" "gyro-plant GYROCOSIM_STEP_TIMES" "$work/$tag.steps.json"
  cp "$work/$tag/logger.rusage.json" "$work/$tag.logger.rusage.json"
  if [ "$formats" = hdf5 ]; then
    stat -c %s "$work/$tag/run/run.h5" > "$work/$tag.h5-bytes.txt" || die "$tag: no run.h5"
  else
    [ ! -e "$work/$tag/run/run.h5" ] || die "$tag: output.formats [csv] wrote run.h5"
  fi
  rm -rf "$work/$tag/run"/*.csv "$work/$tag/run/run.h5" "$work/$tag/step-times.txt"
  cosim_scenario="" cosim_steps=""
}
echo "bench.sh:       $h5_pairs pairs of $h5_steps-step runs writing the CSVs only and CSV + run.h5"
python3 "$report" scenario "$base_scenario" "$h5_steps" "$work/h5-bench.hdf5.yaml"
{ cat "$work/h5-bench.hdf5.yaml"; echo "output: {formats: [csv]}"; } > "$work/h5-bench.csv.yaml"
"$bin/gyro-sim" "$work/h5-bench.csv.yaml" --out "$work/h5-bench.local" > "$work/h5-bench.local.log" 2>&1 ||
  die "gyro-sim failed on $work/h5-bench.csv.yaml"
for i in $(seq 1 "$h5_pairs"); do
  if [ $((i % 2)) = 1 ]; then order=(csv hdf5); else order=(hdf5 csv); fi
  for t in "${order[@]}"; do h5_cosim "h5-pair.$i.$t" "$t"; done
done
rm -rf "$work/h5-bench.local"

# 6. The other helpers' benchmarks (each prints one JSON object), in the full bench only.
extra=()
if [ "$quick" = 0 ] && [ "${GYROCOSIM_BENCH_EXTRA:-1}" != 0 ]; then
  for f in "$here"/bench/*.sh; do
    name="$(basename "$f" .sh)"
    case "$name" in
      security) continue ;;   # part 5
      lib) continue ;;        # what they share, not a benchmark
      campaign) args=(--quick --domain "$cosim_domain" --out "$work/campaign") ;;
      monitor) args=(--domain "$cosim_domain" --work "$work/monitor") ;;
      *) args=() ;;
    esac
    echo "bench.sh:       deploy/bench/$name.sh ${args[*]}"
    if bash "$f" "${args[@]}" > "$work/extra-$name.json" 2> "$work/extra-$name.log" &&
       python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$work/extra-$name.json" 2> /dev/null; then
      extra+=("$name")
    else
      echo "bench.sh: WARNING: deploy/bench/$name.sh failed (not in bench.json): $(tail -n 2 "$work/extra-$name.log")" >&2
    fi
  done
fi

cut -d' ' -f1-3 /proc/loadavg > "$work/loadavg-end.txt"
python3 "$report" assemble "$work" "$out"
if [ -s "$work/cosim.steps.json" ]; then
  /usr/bin/python3 "$report" histogram "$work/cosim.steps.json" "$(dirname "$out")/step-histogram.png"  # Debian's matplotlib
fi
python3 - "$work" "$out" "${extra[@]}" <<'PY' || die "could not add the other benchmarks to $out"
import json, os, sys
work, out, names = sys.argv[1], sys.argv[2], sys.argv[3:]
data = json.load(open(out))
data["extra"] = {n: json.load(open(os.path.join(work, f"extra-{n}.json"))) for n in names}
json.dump(data, open(out, "w"), indent=2)
PY
# bench.json's HDF5 keys (the medians over the pairs; each pair kept in h5_pairs).
python3 - "$work" "$out" "$h5_steps" <<'PY' || die "could not add the HDF5 figures to $out"
import glob, json, os, statistics, sys
work, out, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
load = lambda p: json.load(open(os.path.join(work, p)))
def logger_rows_per_cpu_s(tag):
    r = load(f"{tag}.logger.rusage.json")
    cpu = r["self_cpu_s"] if r["self_cpu_s"] >= 0 else r["user_s"] + r["sys_s"]
    return 4 * (steps + 1) / cpu
pairs = []
for i in range(1, len(glob.glob(os.path.join(work, "h5-pair.*.hdf5.steps.json"))) + 1):
    h5, csv = f"h5-pair.{i}.hdf5", f"h5-pair.{i}.csv"
    pairs.append({"steps": steps, "h5_p50_us": load(f"{h5}.steps.json")["p50_us"],
                  "noh5_p50_us": load(f"{csv}.steps.json")["p50_us"],
                  "h5_logger_rows_per_cpu_s": logger_rows_per_cpu_s(h5),
                  "noh5_logger_rows_per_cpu_s": logger_rows_per_cpu_s(csv),
                  "h5_file_bytes": int(open(os.path.join(work, f"{h5}.h5-bytes.txt")).read())})
m = lambda k: statistics.median(p[k] for p in pairs)
data = json.load(open(out))
data.update({"h5_step_p50_us": m("h5_p50_us"), "noh5_step_p50_us": m("noh5_p50_us"),
             "h5_overhead_ratio": m("h5_p50_us") / m("noh5_p50_us"),
             "h5_logger_rows_per_cpu_s": m("h5_logger_rows_per_cpu_s"),
             "noh5_logger_rows_per_cpu_s": m("noh5_logger_rows_per_cpu_s"),
             "h5_bytes_per_row": m("h5_file_bytes") / (4 * (steps + 1)), "h5_pairs": pairs})
json.dump(data, open(out, "w"), indent=2)
print(f"  run.h5, {len(pairs)} alternated pairs of {steps} steps: step p50 {data['h5_step_p50_us']:.1f} us against "
      f"{data['noh5_step_p50_us']:.1f} us with the CSVs only (x {data['h5_overhead_ratio']:.2f}); the logger "
      f"{data['h5_logger_rows_per_cpu_s']:.0f} rows per CPU-s with run.h5, {data['noh5_logger_rows_per_cpu_s']:.0f} without; "
      f"run.h5 {data['h5_bytes_per_row']:.1f} bytes per row")
PY
echo "bench.sh: wrote $out"

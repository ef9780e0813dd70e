#!/usr/bin/env bash
# What gyro-monitor with its page open costs the lockstep step (issue 17), measured:
#   deploy/bench/monitor.sh [--steps N] [--pairs P] [--domain D] [--work DIR]
# Runs the bench voyage (tests/bench/scenarios/voyage-3h.yaml cut to N steps, default 20,000)
# distributed, in P pairs (default 3) alternated within one run of this script (the order
# reversed every other pair, so that a drift of this shared machine's speed weighs on both
# alike): `none` (no observer) and `page` (gyro-monitor, and Debian's chromium headless with
# the page open: tests/monitor/browser.js hold). Each run is timed by the plant's own clock
# (GYROCOSIM_STEP_TIMES) and its tables must equal gyro-sim's. Prints one JSON object: the
# medians over the pairs of the step p50 of each and of the per-pair ratio page / none, and
# the frames per second the page got. Domain D (default 229). GYROCOSIM_BIN_DIR: the programs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
source "$repo/deploy/launch/roles.sh"
source "$repo/deploy/launch/shm.sh"
source "$repo/deploy/launch/proc.sh"
die() { echo "bench/monitor.sh: $*" >&2; exit 1; }

steps=20000 pairs=3 domain=229 work=""
while [ $# -gt 0 ]; do
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --pairs) pairs="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) die "unknown argument $1 (usage: see the head of this file)" ;;
  esac
done
[[ "$steps" =~ ^[0-9]+$ ]] && [ "$steps" -ge 100 ] || die "--steps $steps: expected an integer >= 100"
[[ "$pairs" =~ ^[0-9]+$ ]] && [ "$pairs" -ge 1 ] || die "--pairs $pairs: expected an integer >= 1"
bin="${GYROCOSIM_BIN_DIR:-$repo/build/bin}"
for s in sim monitor "${GYROCOSIM_ROLES[@]}"; do [ -x "$bin/gyro-$s" ] || die "$bin/gyro-$s not built"; done
[ -d "$repo/deploy/monitor/node_modules/puppeteer-core" ] || die "puppeteer-core missing: run deploy/setup.sh"
export GYROCOSIM_BIN_DIR="$bin" GYROCOSIM_PROFILE=local
work="${work:-$(mktemp -d /tmp/gyro-bench-monitor.XXXXXX)}"
mkdir -p "$work"
shm_file="$work/shm-files"
: > "$shm_file"
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  local left
  left="$(shm_leftovers "$shm_file" "$domain" | sort -u)"
  [ -z "$left" ] || rm -f $left
}
trap cleanup EXIT

scenario="$work/voyage-$steps.yaml"
python3 "$repo/tests/bench/bench_report.py" scenario "$repo/tests/bench/scenarios/voyage-3h.yaml" "$steps" "$scenario"
"$bin/gyro-sim" "$scenario" --out "$work/reference" > "$work/reference.log" 2>&1 || die "gyro-sim failed: $(cat "$work/reference.log")"

# one_run DIR VARIANT
one_run() {
  local dir="$1" v="$2" s c run_id mon="" page=""
  rm -rf "$dir"
  mkdir -p "$dir/logs"
  run_id="$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')"
  if [ "$v" = page ]; then
    "$repo/deploy/launch/monitor.sh" --domain "$domain" --run-id "$run_id" --scenario "$scenario" \
      --listen 127.0.0.1:0 > "$dir/logs/monitor.log" 2>&1 &
    mon=$!
    pids+=($!)
    local url="" t
    for t in $(seq 200); do
      url="$(sed -n 's|^gyro-monitor: \(http://[^ ]*\) .*|\1|p' "$dir/logs/monitor.log")"
      [ -n "$url" ] && break
      sleep 0.05
    done
    [ -n "$url" ] || die "gyro-monitor did not start: $(cat "$dir/logs/monitor.log")"
    PAGE_OPEN_FILE="$dir/page-open" node "$repo/tests/monitor/browser.js" hold "$url" > "$dir/page.json" 2> "$dir/page.err" &
    page=$!
    pids+=($!)
    for t in $(seq 600); do [ -f "$dir/page-open" ] && break; exited "$page" && break; sleep 0.1; done
    [ -f "$dir/page-open" ] || die "the browser did not open the page: $(cat "$dir/page.err")"
  fi
  local -A pid=()
  for s in "${GYROCOSIM_ROLES[@]}"; do
    local extra=()
    [ "$s" = logger ] && extra=(--out "$dir/run")
    GYROCOSIM_STEP_TIMES="$dir/step-times.txt" \
      "$repo/deploy/launch/$s.sh" "$scenario" --domain "$domain" --run-id "$run_id" "${extra[@]}" \
      > "$dir/logs/$s.log" 2>&1 &
    pid[$s]=$!
    pids+=($!)
  done
  sleep 0.5
  shm_track "$shm_file" "${pid[@]}" $mon
  for s in "${GYROCOSIM_ROLES[@]}"; do
    c=0
    wait "${pid[$s]}" || c=$?
    [ "$c" -eq 0 ] || { tail -n 3 "$dir"/logs/*.log >&2; die "$v: $s exited $c ($dir)"; }
  done
  if [ -n "$page" ]; then
    kill -TERM "$page"; wait "$page" || die "the page: $(cat "$dir/page.err")"
    kill -TERM "$mon"; wait "$mon" || true
  fi
  pids=()
  for f in truth measurements torques vehicle; do
    cmp -s "$work/reference/$f.csv" "$dir/run/$f.csv" || die "$v: $f.csv differs from gyro-sim's ($dir)"
  done
  python3 "$repo/tests/bench/bench_report.py" step-times "$dir/step-times.txt" "gyro-plant GYROCOSIM_STEP_TIMES" \
    "$dir.steps.json"
  rm -rf "$dir/run"/*.csv "$dir/run/run.h5" "$dir/step-times.txt"
}

for r in $(seq 1 "$pairs"); do
  order=(none page)
  [ $((r % 2)) = 0 ] && order=(page none)
  for v in "${order[@]}"; do
    one_run "$work/$v.$r" "$v"
    echo "bench/monitor.sh: $v pair $r: step p50 $(python3 -c 'import json,sys; print(round(json.load(open(sys.argv[1]))["p50_us"],1))' "$work/$v.$r.steps.json") us" >&2
  done
done

python3 - "$work" "$steps" "$pairs" <<'PY'
import json, statistics, sys
work, steps, pairs = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
p50 = {v: [json.load(open(f"{work}/{v}.{r}.steps.json"))["p50_us"] for r in range(1, pairs + 1)] for v in ("none", "page")}
fps = [json.load(open(f"{work}/page.{r}/page.json"))["frames_per_s"] for r in range(1, pairs + 1)]
print(json.dumps({
    "steps": steps, "pairs": pairs,
    "none_step_p50_us": round(statistics.median(p50["none"]), 2),
    "page_step_p50_us": round(statistics.median(p50["page"]), 2),
    "page_over_none_ratio": round(statistics.median(p / n for p, n in zip(p50["page"], p50["none"])), 4),
    "pairs_p50_us": {"none": p50["none"], "page": p50["page"]},
    "page_frames_per_s": round(statistics.median(f for f in fps if f is not None), 2),
}))
PY

#!/usr/bin/env bash
# What gyro-monitor with its page open costs the lockstep step (issue 17), measured:
#   deploy/bench/monitor.sh [--steps N] [--pairs P] [--domain D] [--work DIR]
# Runs the bench voyage (tests/bench/scenarios/voyage-3h.yaml cut to N steps, default 20,000)
# distributed, in P pairs (default 3) alternated within one run of this script (the order
# reversed every other pair, so that a drift of this shared machine's speed weighs on both
# alike): `none` (no observer) and `page` (gyro-monitor, and Debian's chromium headless with
# the page open for 5 s before the run starts: tests/monitor/browser.js hold). Each run is timed by the plant's own clock
# (GYROCOSIM_STEP_TIMES) and its tables must equal gyro-sim's. Prints one JSON object: the
# medians over the pairs of the step p50 of each and of the per-pair ratio page / none, and
# the frames per second the page got. Domain D (default 229). GYROCOSIM_BIN_DIR: the programs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
die() { echo "bench/monitor.sh: $*" >&2; exit 1; }

steps=20000 pairs=3 domain=229 work="" settle_s=5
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
source "$here/lib.sh"
for s in sim monitor "${GYROCOSIM_ROLES[@]}"; do [ -x "$bin/gyro-$s" ] || die "$bin/gyro-$s not built"; done
[ -d "$repo/deploy/monitor/node_modules/puppeteer-core" ] || die "puppeteer-core missing: run deploy/setup.sh"
export GYROCOSIM_BIN_DIR="$bin" GYROCOSIM_PROFILE=local
bench_prepare monitor

# one_run DIR VARIANT
one_run() {
  local dir="$1" v="$2" run_id mon="" page=""
  rm -rf "$dir"
  mkdir -p "$dir/logs"
  run_id="$(new_bench_run_id)"
  if [ "$v" = page ]; then
    bench_clear_domain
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
    # The run starts on a page that has been open a while, as a person's would be: in its first
    # seconds on a page, chromium here works about twice as hard (13 % of a CPU in the first
    # 2.5 s after loading it, 7 % after that, the frames arriving all along).
    sleep "$settle_s"
  fi
  watched="$mon" bench_loop "$dir" "$run_id" || { tail -n 3 "$dir"/logs/*.log >&2; die "$v: the run failed ($dir)"; }
  if [ -n "$page" ]; then
    kill -TERM "$page"; wait "$page" || die "the page: $(cat "$dir/page.err")"
    kill -TERM "$mon"; wait "$mon" || true
  fi
  pids=()
  bench_result "$dir" "$v"
}

for r in $(seq 1 "$pairs"); do
  order=(none page)
  [ $((r % 2)) = 0 ] && order=(page none)
  for v in "${order[@]}"; do
    one_run "$work/$v.$r" "$v"
    echo "bench/monitor.sh: $v pair $r: step p50 $(bench_p50 "$work/$v.$r") us" >&2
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

#!/usr/bin/env bash
# What gyro-monitor with its page open costs the lockstep step (issue 17), measured:
#   deploy/bench/monitor.sh [--steps N] [--cycles C] [--window S] [--domain D] [--work DIR]
# One distributed run of the bench voyage (tests/bench/scenarios/voyage-3h.yaml cut to N
# steps, default 1,500,000: about two minutes), timed step by step by the plant's own clock
# (GYROCOSIM_STEP_TIMES), its tables checked against gyro-sim's. Meanwhile monitor-windows.js
# alternates windows of S seconds (default 6): none (no observer), page (gyro-monitor started,
# its page open in Debian's headless chromium), none, ..., C page windows (default 6), each
# between two none windows. Alternating within one run cancels this shared machine's drift,
# which between separate runs scatters the step p50 by more than the 5 % to be shown. The first
# second of each window (the monitor joining or leaving, the page loading) is left out.
# Prints one JSON object: the step p50 of all none windows' steps and of all page windows',
# the median over the page windows of the ratio of its p50 to the mean of its two neighbours'
# (`page_over_none_ratio`), those ratios, the frames per second the page got and the CPU the
# browser used in each kind of window. Domain D (default 229). GYROCOSIM_BIN_DIR: the programs.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
die() { echo "bench/monitor.sh: $*" >&2; exit 1; }

steps=1500000 cycles=6 window_s=6 domain=229 work=""
while [ $# -gt 0 ]; do
  [ $# -ge 2 ] || die "$1: a value is missing (usage: see the head of this file)"
  case "$1" in
    --steps) steps="$2"; shift 2 ;;
    --cycles) cycles="$2"; shift 2 ;;
    --window) window_s="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    *) die "unknown argument $1 (usage: see the head of this file)" ;;
  esac
done
[[ "$steps" =~ ^[0-9]+$ ]] && [ "$steps" -ge 1000 ] || die "--steps $steps: expected an integer >= 1000"
[[ "$cycles" =~ ^[0-9]+$ ]] && [ "$cycles" -ge 1 ] && [ "$cycles" -le 100 ] || die "--cycles $cycles: expected an integer in [1, 100]"
[[ "$window_s" =~ ^[0-9]+$ ]] && [ "$window_s" -ge 2 ] && [ "$window_s" -le 600 ] ||
  die "--window $window_s: expected whole seconds in [2, 600]"
bin="${GYROCOSIM_BIN_DIR:-$repo/build/bin}"
source "$here/lib.sh"
for s in sim monitor "${GYROCOSIM_ROLES[@]}"; do [ -x "$bin/gyro-$s" ] || die "$bin/gyro-$s not built"; done
[ -d "$repo/deploy/monitor/node_modules/puppeteer-core" ] || die "puppeteer-core missing: run deploy/setup.sh"
export GYROCOSIM_BIN_DIR="$bin" GYROCOSIM_PROFILE=local
bench_prepare monitor

dir="$work/run"
rm -rf "$dir"
mkdir -p "$dir/logs"
run_id="$(new_bench_run_id)"
bench_clear_domain
python3 - "$work/windows-config.json" "$repo/deploy/launch/monitor.sh" "$domain" "$run_id" "$scenario" \
  "$dir/step-times.txt" "$cycles" "$window_s" "$shm_file" "$work/windows.json" <<'PY'
import json, sys
out, launch, domain, run_id, scenario, started, cycles, window, shm, windows = sys.argv[1:]
json.dump({"launch": [launch, "--domain", domain, "--run-id", run_id, "--scenario", scenario, "--listen", "127.0.0.1:0"],
           "started_file": started, "cycles": int(cycles), "window_s": int(window), "shm_file": shm, "out": windows},
          open(out, "w"))
PY
node "$here/monitor-windows.js" "$work/windows-config.json" &   # says each window on stderr
driver=$!
pids+=("$driver")
echo "bench/monitor.sh: $steps steps; $cycles page windows of $window_s s, each between two without it" >&2
bench_loop "$dir" "$run_id" || { for f in "$dir"/logs/*.log; do log_tail "$f" 3; done >&2; die "the run failed ($dir)"; }
for t in $(seq 150); do exited "$driver" && break; sleep 0.1; done   # closing the browser
exited "$driver" || die "the run ended before the windows did: give it more --steps"
wait "$driver" || die "the windows' driver failed (see above)"
pids=()
python3 "$repo/tests/bench/bench_report.py" window-steps "$dir/step-times.txt" "$work/windows.json" 1 > "$work/monitor.json" ||
  die "could not sum up the windows (see above)"
bench_result "$dir" run
rm -rf "$work/reference"   # gyro-sim's tables of the whole run, about 400 bytes a step
cat "$work/monitor.json"

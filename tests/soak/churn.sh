#!/usr/bin/env bash
# The churn soak: many short runs one after another through deploy/run.sh, on one domain.
#   tests/soak/churn.sh [--runs N] [--domain N] [--bin DIR] [--work DIR]
# Each run must complete with gyro-sim's tables, bit for bit, and leave no process and no
# /dev/shm file behind; the services' open file descriptors and the /dev/shm files a run
# uses (sampled in the middle of each run) must not grow from run to run. Prints each
# run's wall time. Defaults: 50 runs, domain 138, build/bin, /tmp/gyrocosim-churn.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
runs=50 domain=138 bin="$repo/build/bin" work="${TMPDIR:-/tmp}/gyrocosim-churn"
usage() { echo "usage: $0 [--runs N] [--domain N] [--bin DIR] [--work DIR]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) [ $# -ge 2 ] || usage; runs="$2"; shift 2 ;;
    --domain) [ $# -ge 2 ] || usage; domain="$2"; shift 2 ;;
    --bin) [ $# -ge 2 ] || usage; bin="$2"; shift 2 ;;
    --work) [ $# -ge 2 ] || usage; work="$2"; shift 2 ;;
    *) usage ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || { echo "churn.sh: --runs $runs: expected a positive integer" >&2; exit 2; }
set -- "$bin" "$domain" "$work"
source "$repo/tests/integration/lib.sh"

# 40 s of the integration flight (400 steps) at 8 x real time: each run is mostly
# start-up and shutdown, with 5 s in between to look at the running services. (At 20 x,
# 2 s, a script starved by a loaded machine (ctest -j4) looked only once the services
# were done or closing their files, and found a service gone or fewer fds.)
scenario="$WORK/churn.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "duration: 180, pace: fast=>duration: 40, pace: 8"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
services=(trajectory plant correction logger)
declare -A first_fds
first_shm=""
total_ms=0
for i in $(seq "$runs"); do
  out="$WORK/run"
  rm -rf "$out"
  begin=$(date +%s%N)
  "$REPO/deploy/run.sh" "$scenario" --out "$out" --domain "$DOMAIN" > "$WORK/run.out" 2>&1 &
  runner=$!
  ALL_PIDS+=("$runner")
  # In the middle of the run (all endpoints matched, files open): fds and /dev/shm files.
  fds=""
  until [ -f "$out/truth.csv" ] && [ "$(wc -l < "$out/truth.csv")" -ge 50 ]; do
    exited "$runner" && fail "run $i: run.sh ended before the run could be sampled: $(cat "$WORK/run.out")"
    [ $((($(date +%s%N) - begin) / 1000000000)) -lt 120 ] || fail "run $i: no progress within 120 s"
    sleep 0.02
  done
  : > "$WORK/shm-sample"
  for s in "${services[@]}"; do
    pid="$(pid_of "$s")"
    [ -n "$pid" ] || fail "run $i: no gyro-$s running in the middle of the run: $(cat "$WORK/run.out")"
    n="$(find "/proc/$pid/fd" -mindepth 1 -maxdepth 1 2>/dev/null | wc -l)"
    fds="$fds $s=$n"
    shm_track "$WORK/shm-sample" "$pid"
    if [ "$i" = 1 ]; then
      first_fds[$s]="$n"
    elif [ "$n" -gt "${first_fds[$s]}" ]; then
      fail "run $i: $s has $n open fds, run 1 had ${first_fds[$s]}"
    fi
  done
  # A sample is of the middle only if the logger was still writing after it.
  [ "$(wc -l < "$out/truth.csv")" -lt 402 ] ||
    fail "run $i: sampled only after the last step was written (a machine too loaded to sample the run)"
  shm_now="$(wc -l < "$WORK/shm-sample")"
  code=0
  wait "$runner" || code=$?
  ms=$((($(date +%s%N) - begin) / 1000000))
  total_ms=$((total_ms + ms))
  [ -f "$out/logs/shm-files" ] && cat "$out/logs/shm-files" >> "$SHM_TRACK"
  [ "$code" -eq 0 ] || { cat "$WORK/run.out" >&2; fail "run $i: run.sh exited $code"; }
  same_tables "$WORK/local" "$out"
  [ -z "$(on_domain)" ] || fail "run $i: processes left: $(on_domain)"
  left="$(shm_leftovers "$SHM_TRACK" "$DOMAIN")"
  [ -z "$left" ] || fail "run $i: /dev/shm files left: $left"
  if [ "$i" = 1 ]; then first_shm="$shm_now"; elif [ "$shm_now" -gt "$first_shm" ]; then
    fail "run $i: the run used $shm_now /dev/shm files, run 1 used $first_shm"
  fi
  echo "run $i/$runs: ok in $(awk -v ms="$ms" 'BEGIN { printf "%.1f s", ms / 1000 }'); fds:$fds; /dev/shm files in use: $shm_now"
done
echo "churn: $runs runs, each equal to gyro-sim, no process, fd or /dev/shm leak;" \
     "$(awk -v ms="$total_ms" -v n="$runs" 'BEGIN { printf "%.1f s in all, %.1f s per run", ms / 1000, ms / 1000 / n }')"

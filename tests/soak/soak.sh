#!/usr/bin/env bash
# The soak test: the four services for H simulated hours at dt = 0.1 s on a ship voyage
# with course changes (tests/soak/make_voyage.py; 24 h = 864,000 steps).
#   tests/soak/soak.sh [--sim-hours H] [--domain N] [--once] [--bin DIR] [--work DIR]
#                      [--rss-growth-mb M]
# Checks that every step appears exactly once in every table and that the tables equal
# gyro-sim's bit for bit; that a second run is bit-identical to the first (--once skips
# it, for long soaks: the first is still checked against gyro-sim); that no service's
# resident memory grows by more than M MB (default 5) between 10 % and 90 % of the run
# (after warm-up: the histories are preallocated and the cores keep no per-step state,
# so any growth is a leak); that neither its open file descriptors nor the /dev/shm
# files the run uses grow. Prints the wall time, the steps per second, and each
# service's RSS at 10 % and 90 %. Defaults: 1 h, domain 137, build/bin, /tmp/gyrocosim-soak.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
hours=1 domain=137 once=0 bin="$repo/build/bin" work="${TMPDIR:-/tmp}/gyrocosim-soak" growth_mb=5
usage() { echo "usage: $0 [--sim-hours H] [--domain N] [--once] [--bin DIR] [--work DIR] [--rss-growth-mb M]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --sim-hours) [ $# -ge 2 ] || usage; hours="$2"; shift 2 ;;
    --domain) [ $# -ge 2 ] || usage; domain="$2"; shift 2 ;;
    --once) once=1; shift ;;
    --bin) [ $# -ge 2 ] || usage; bin="$2"; shift 2 ;;
    --work) [ $# -ge 2 ] || usage; work="$2"; shift 2 ;;
    --rss-growth-mb) [ $# -ge 2 ] || usage; growth_mb="$2"; shift 2 ;;
    *) usage ;;
  esac
done
[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] || { echo "soak.sh: --domain $domain: expected 0..232" >&2; exit 2; }
set -- "$bin" "$domain" "$work"
source "$repo/tests/integration/lib.sh"

scenario="$WORK/voyage.yaml"
python3 "$here/make_voyage.py" "$hours" "$scenario" || fail "could not make the scenario"
begin=$(date +%s%N)
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
sim_ms=$((($(date +%s%N) - begin) / 1000000))
steps=$(($(wc -l < "$WORK/local/truth.csv") - 2))
reference_bytes=$(stat -c %s "$WORK/local/truth.csv")
services=(trajectory plant correction logger)

# sample NAME: each service's VmRSS [kB] and open fds, and the /dev/shm files the run uses.
declare -A RSS FDS SHM
sample() {
  local name="$1" s pid shm_list="$WORK/shm-sample"
  : > "$shm_list"
  for s in "${services[@]}"; do
    pid="${PID[$s]}"
    # Sampled while the run is under way: a service already gone is a failure, said so.
    local rss="" fds=()
    rss="$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status" 2>/dev/null)" || true
    fds=(/proc/"$pid"/fd/*)
    [ -n "$rss" ] && [ -e "${fds[0]}" ] || fail "sample at $name: $s (pid $pid) is no longer running"
    RSS[$name.$s]="$rss"
    FDS[$name.$s]="${#fds[@]}"
  done
  shm_track "$shm_list" "${PID[@]}"
  SHM[$name]="$(wc -l < "$shm_list")"
  cat "$shm_list" >> "$SHM_TRACK"
}

# soak_run OUT: one distributed run, sampled at 10 % and 90 % of its steps (by the size
# of truth.csv against gyro-sim's); fails unless every service exits 0.
soak_run() {
  local out="$1" run_id s size sampled=0 t0
  mkdir -p "$out/logs"
  run_id="$(new_run_id)"
  PID=()
  t0=$(date +%s%N)
  for s in "${services[@]}"; do
    local extra=()
    [ "$s" = logger ] && extra=(--out "$out")
    start "$s" "$out/logs/$s.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  done
  while :; do
    local running=0
    for s in "${services[@]}"; do exited "${PID[$s]}" || running=1; done
    [ "$running" = 1 ] || break
    size=$(stat -c %s "$out/truth.csv" 2>/dev/null || echo 0)
    if [ "$sampled" = 0 ] && [ $((size * 10)) -ge "$reference_bytes" ]; then sample "$out.10"; sampled=1; fi
    if [ "$sampled" = 1 ] && [ $((size * 100)) -ge $((reference_bytes * 90)) ]; then sample "$out.90"; sampled=2; fi
    sleep 0.2
  done
  WALL_MS=$((($(date +%s%N) - t0) / 1000000))
  wait_all 10
  for s in "${services[@]}"; do
    [ "${CODE[$s]}" -eq 0 ] || { tail -n 5 "$out"/logs/*.log >&2; fail "$s exited with ${CODE[$s]}"; }
  done
  [ "$sampled" = 2 ] || fail "the run ended before it could be sampled at 10 % and 90 % (too short?)"
  check_tables "$out" "$WORK/local" --complete --status completed
}

# report OUT LABEL: the run's figures; fails on growth.
report() {
  local out="$1" label="$2" s a b growth limit_kb=$((growth_mb * 1024)) bad=""
  echo "$label: $steps steps in $(awk -v ms="$WALL_MS" 'BEGIN { printf "%.1f s wall", ms / 1000 }')" \
       "($(awk -v ms="$WALL_MS" -v n="$steps" 'BEGIN { printf "%.0f", n / (ms / 1000) }') steps/s," \
       "start-up included)"
  printf '  %-11s %12s %12s %9s %8s %8s\n' service "RSS@10% kB" "RSS@90% kB" "growth" "fds@10%" "fds@90%"
  for s in "${services[@]}"; do
    a="${RSS[$out.10.$s]}" b="${RSS[$out.90.$s]}"
    growth=$((b - a))
    printf '  %-11s %12d %12d %+9d %8d %8d\n' "$s" "$a" "$b" "$growth" "${FDS[$out.10.$s]}" "${FDS[$out.90.$s]}"
    [ "$growth" -le "$limit_kb" ] || bad="$bad $s: RSS grew by $growth kB (> $growth_mb MB);"
    [ "${FDS[$out.90.$s]}" -le "${FDS[$out.10.$s]}" ] ||
      bad="$bad $s: open fds grew from ${FDS[$out.10.$s]} to ${FDS[$out.90.$s]};"
  done
  echo "  /dev/shm files in use by the run: ${SHM[$out.10]} at 10 %, ${SHM[$out.90]} at 90 %"
  [ "${SHM[$out.90]}" -le "${SHM[$out.10]}" ] || bad="$bad /dev/shm files grew;"
  [ -z "$bad" ] || fail "$label:$bad"
}

echo "soak: $hours h simulated, $steps steps of 0.1 s, scenario $scenario"
echo "gyro-sim: $(awk -v ms="$sim_ms" -v n="$steps" 'BEGIN { printf "%.1f s wall, %.0f steps/s", ms / 1000, n / (ms / 1000) }')"
soak_run "$WORK/run1"
report "$WORK/run1" "distributed run 1"
if [ "$once" = 0 ]; then
  soak_run "$WORK/run2"
  report "$WORK/run2" "distributed run 2"
  same_tables "$WORK/run1" "$WORK/run2"
  echo "the two distributed runs are bit-identical (and equal gyro-sim)"
else
  echo "--once: one distributed run, equal to gyro-sim"
fi

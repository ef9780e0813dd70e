#!/usr/bin/env bash
# The main job: the distributed co-simulation of one scenario, end to end.
#   deploy/run.sh [SCENARIO.yaml] [--out DIR] [--domain N]
# Installs what is missing (setup.sh), builds if needed, starts the services (launch/roles.sh) as
# separate processes through deploy/launch/<service>.sh, shows progress, waits, stops
# everything if one fails (naming it), removes the run's Fast DDS shared-memory files and
# prints the summary. Default scenario: deploy/scenarios/default.yaml; output:
# runs/<name>-<UTC timestamp>/ (the service logs go to its logs/).
# GYROCOSIM_BIN_DIR=dir uses the programs there and skips the build.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
source "$here/launch/shm.sh"
source "$here/launch/proc.sh"   # exited, log_tail
source "$here/launch/roles.sh"
services=("${GYROCOSIM_ROLES[@]}")

die() { echo "run.sh: $*" >&2; exit 1; }
usage() { echo "usage: deploy/run.sh [SCENARIO.yaml] [--out DIR] [--domain N] [--monitor [PORT]]" >&2; exit 1; }

scenario="" out="" domain=0 monitor_port="" monitor_pid=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) [ $# -ge 2 ] || usage; out="$2"; shift 2 ;;
    --domain) [ $# -ge 2 ] || usage; domain="$2"; shift 2 ;;
    # --monitor [PORT]: gyro-monitor's page of this run on 127.0.0.1:PORT (default 8080).
    --monitor) monitor_port=8080; if [[ "${2:-}" =~ ^[0-9]+$ ]]; then monitor_port="$2"; shift; fi; shift ;;
    -h|--help) usage ;;
    -*) echo "run.sh: unknown option $1" >&2; usage ;;
    *) [ -z "$scenario" ] || die "more than one scenario: $scenario and $1"; scenario="$1"; shift ;;
  esac
done
[[ "$domain" =~ ^[0-9]+$ ]] && [ "$domain" -le 232 ] || die "--domain $domain: expected an integer in [0, 232]"
scenario="${scenario:-$repo/deploy/scenarios/default.yaml}"
[ -r "$scenario" ] || die "scenario file $scenario not found"
scenario="$(cd "$(dirname "$scenario")" && pwd)/$(basename "$scenario")"

"$here/setup.sh"

if [ -z "${GYROCOSIM_BIN_DIR:-}" ]; then
  build="$repo/build"
  echo "run.sh: building in $build (log: $build/run-build.log)"
  mkdir -p "$build"
  if ! { [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release; } \
         > "$build/run-build.log" 2>&1 ||
     ! cmake --build "$build" -j2 >> "$build/run-build.log" 2>&1; then
    tail -n 30 "$build/run-build.log" >&2
    die "the build failed (see $build/run-build.log)"
  fi
fi

# Refuse a bad scenario file before starting anything (one clear message, not four).
if ! check="$("$here/launch/trajectory.sh" "$scenario" --check 2>&1)"; then
  echo "$check" | sed 's/^gyro-trajectory: //' >&2
  die "the scenario file is not valid: nothing was started"
fi
# After a failure the others stop by themselves once they see it: at once when the failed
# service said so, within cosim.liveliness_timeout when it was killed or hung. run.sh
# waits that long (plus a margin) before it stops them itself.
lease="$("${GYROCOSIM_BIN_DIR:-$repo/build/bin}/gyro-sim" "$scenario" --print-lease)" ||
  die "gyro-sim could not read cosim.liveliness_timeout from $scenario"
grace_ticks="$(python3 -c "import math,sys; print(math.ceil((float(sys.argv[1]) + 3.0) * 10))" "$lease")"

if [ -z "$out" ]; then
  name="$(sed -n 's/^name:[[:space:]]*\([^[:space:]#]*\).*/\1/p' "$scenario" | head -n 1)"
  name="${name:-$(basename "$scenario" .yaml)}"
  out="$repo/runs/$name-$(date -u +%Y%m%dT%H%M%SZ)"
fi
mkdir -p "$out/logs"
out="$(cd "$out" && pwd)"
logs="$out/logs"
run_id="$(od -An -N8 -tu8 /dev/urandom | tr -d ' ')"
track="$logs/shm-files"
: > "$track"

# Indexed by the position of the service in $services.
pids=()
codes=()
stopped_by_us=()
# The indices of the services still running.
alive() {
  local i
  for i in "${!pids[@]}"; do exited "${pids[$i]}" || echo "$i"; done
  return 0
}

# Stops what still runs: TERM (and CONT, so that a stopped service can act on it), then
# KILL after a grace period. Records which services had to be stopped.
stop_all() {
  local i t
  for i in $(alive); do
    stopped_by_us[$i]=1
    kill -TERM "${pids[$i]}" 2>/dev/null || true
    kill -CONT "${pids[$i]}" 2>/dev/null || true
  done
  for t in $(seq 50); do [ -z "$(alive)" ] && break; sleep 0.1; done
  for i in $(alive); do
    echo "run.sh: ${services[$i]} does not stop: killing it" >&2
    kill -KILL "${pids[$i]}" 2>/dev/null || true
  done
  for i in "${!pids[@]}"; do wait "${pids[$i]}" 2>/dev/null || true; done
}

# Removes the run's shared-memory files that outlived it (after a crash); fails if any stays.
clean_shm() {
  local left
  left="$(shm_leftovers "$track" "$domain")"
  [ -z "$left" ] && return 0
  echo "run.sh: removing $(wc -l <<< "$left") Fast DDS shared-memory file(s) left by this run" >&2
  # Only this run's own files: `fastdds shm clean` would also take the files of other
  # runs on this host that are being created or locked at that moment (it tries an
  # exclusive lock on every lock file), and a participant then listens on a port file
  # its peers no longer find: a run that never discovers itself (seen under ctest -j4).
  rm -f $left
  left="$(shm_leftovers "$track" "$domain")"
  [ -z "$left" ] || { echo "run.sh: could not remove: $left" >&2; return 1; }
}

# Port files of this domain that nobody uses (left by a run that crashed): a service of
# this run that opens one could read a stale message of that run from it. Removed first.
stale="$(shm_leftovers /dev/null "$domain")"
if [ -n "$stale" ]; then
  echo "run.sh: removing $(wc -l <<< "$stale") stale Fast DDS shared-memory file(s) of domain $domain" >&2
  rm -f $stale
fi

# --monitor: gyro-monitor stops with the run.
stop_monitor() {
  [ -n "$monitor_pid" ] || return 0
  kill -TERM "$monitor_pid" 2>/dev/null || true
  wait "$monitor_pid" 2>/dev/null || true
  monitor_pid=""
}
on_signal() {
  trap - INT TERM
  stop_monitor
  echo >&2
  echo "run.sh: interrupted: stopping the services" >&2
  stop_all
  clean_shm || true
  echo "run.sh: run directory (interrupted): $out" >&2
  exit 130
}
trap on_signal INT TERM

echo "run.sh: scenario $scenario, domain $domain, run id $run_id"
echo "run.sh: output $out"
# --monitor: started first, so that its page shows the run from its start.
if [ -n "$monitor_port" ]; then
  "$here/launch/monitor.sh" --domain "$domain" --run-id "$run_id" --scenario "$scenario" \
    --listen "127.0.0.1:$monitor_port" > "$logs/monitor.log" 2>&1 &
  monitor_pid=$!
  for t in $(seq 100); do grep -q '^gyro-monitor: http' "$logs/monitor.log" && break; exited "$monitor_pid" && break; sleep 0.05; done
  grep '^gyro-monitor: http' "$logs/monitor.log" | sed 's/^gyro-monitor: /run.sh: live monitor at /' ||
    { cat "$logs/monitor.log" >&2; die "gyro-monitor did not start (above)"; }
  shm_track "$track" "$monitor_pid"
fi
common=(--domain "$domain" --run-id "$run_id")
for i in "${!services[@]}"; do
  s="${services[$i]}"
  extra=()
  [ "$s" = logger ] && extra=(--out "$out" --progress)
  "$here/launch/$s.sh" "$scenario" "${common[@]}" "${extra[@]}" > "$logs/$s.log" 2>&1 &
  pids[$i]=$!
done

# Wait; show the logger's progress line; on the first failure stop the rest.
failed=""
show_progress=0
[ -t 2 ] && show_progress=1
tick=0
while [ -n "$(alive)" ]; do
  # Sample the shared-memory files the services use (they open them at start-up), often
  # at first, then every few seconds: this loop must not steal CPU from the services.
  if [ "$tick" -lt 8 ] || [ $((tick % 20)) -eq 0 ]; then
    shm_track "$track" $(for i in $(alive); do echo "${pids[$i]}"; done)
  fi
  tick=$((tick + 1))
  for i in "${!pids[@]}"; do
    if [ -z "${codes[$i]:-}" ] && exited "${pids[$i]}"; then
      c=0
      wait "${pids[$i]}" || c=$?
      codes[$i]=$c
      if [ "$c" -ne 0 ] && [ -z "$failed" ]; then failed="${services[$i]}"; fi
    fi
  done
  if [ -n "$failed" ]; then
    # The others stop by themselves when they see the failure (see grace_ticks).
    for t in $(seq "$grace_ticks"); do [ -z "$(alive)" ] && break; sleep 0.1; done
    stop_all
    break
  fi
  if [ "$show_progress" = 1 ] && [ $((tick % 2)) -eq 0 ]; then
    line="$(tail -c 120 "$logs/logger.log" 2>/dev/null || true)"
    line="${line##*$'\r'}"
    [[ "$line" == "t = "* ]] && printf '\r%s' "${line%%$'\n'*}" >&2
  fi
  sleep 0.25
done
[ "$show_progress" = 1 ] && printf '\n' >&2
for i in "${!pids[@]}"; do
  if [ -z "${codes[$i]:-}" ]; then c=0; wait "${pids[$i]}" 2>/dev/null || c=$?; codes[$i]=$c; fi
done
trap - INT TERM
sleep "$([ -n "$monitor_pid" ] && echo 0.5 || echo 0)"  # the page's last frame says how the run ended
stop_monitor

shm_ok=1
clean_shm || shm_ok=0

# The services that failed by themselves first, with their last words; then the rest.
# A service the others lost (killed or hung) is named by them ("lost service X").
culprits="" others="" interrupted="" lost=""
for i in "${!services[@]}"; do
  s="${services[$i]}"
  c="${codes[$i]}"
  if [ "$c" -ne 0 ] && [ -z "$lost" ]; then
    lost="$(tr '\r' '\n' < "$logs/$s.log" | sed -n 's/.*stopped: lost service \([a-z]*\) .*/\1/p' | head -n 1)"
    if [ -n "$lost" ]; then
      echo "run.sh: the services lost $lost (killed or hung?); $s says:" >&2
      tr '\r' '\n' < "$logs/$s.log" | grep -m 1 'stopped: lost service' | sed 's/^/    /' >&2
    fi
  fi
  if [ "$c" -ne 0 ] && [ -n "${stopped_by_us[$i]:-}" ]; then
    echo "run.sh: service $s did not stop by itself (exit $c): run.sh stopped it" >&2
  fi
  case "$c" in
    0) ;;
    2) others="$others $s" ;;
    130|143) [ -n "${stopped_by_us[$i]:-}" ] || interrupted="$interrupted $s" ;;
    *) culprits="$culprits $s"
       if [ "$c" -eq 137 ]; then why="was killed (SIGKILL)"; elif [ "$c" -gt 128 ]; then why="died of signal $((c - 128))"; else why="failed"; fi
       echo "run.sh: service $s $why (exit $c); last lines of $logs/$s.log:" >&2
       log_tail "$logs/$s.log" 5 | sed 's/^/    /' >&2 ;;
  esac
done
[ -z "$interrupted" ] || echo "run.sh: interrupted:$interrupted" >&2
[ -z "$others" ] || echo "run.sh: stopped because of it:$others (logs in $logs)" >&2
# A secure start-up that stalled (Fast DDS 2.9.1) is started again by the launch scripts
# themselves, once (launch/common.sh, gyrocosim_run_retrying_startup): said here too.
retried="$(grep -l 'NOTE: the secure start-up stalled' "$logs"/*.log 2>/dev/null | xargs -r -n 1 basename | sed 's/\.log$//' | tr '\n' ' ' || true)"
[ -z "$retried" ] || echo "run.sh: the secure start-up stalled (Fast DDS 2.9.1's secure discovery); started once more by" \
                          "the launch scripts: ${retried% } (see $logs)" >&2
if [ -n "$culprits$others$interrupted" ]; then
  if [ -z "$culprits" ] && [ -n "$lost" ]; then culprits=" $lost (lost)"; fi
  die "the run failed:${culprits:-$others$interrupted} (run directory: $out)"
fi
[ "$shm_ok" = 1 ] || die "shared-memory files of this run were left behind"

python3 - "$out/summary.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
def num(v, fmt):
    return "n/a" if v is None else format(v, fmt)
print(f"run.sh: {s['scenario']}: {s['status']}, {s['steps']} steps, {s['simulated_s']:.1f} s simulated "
      f"in {s['wall_s']:.2f} s wall (real-time factor {s['real_time_factor']:.1f})")
print(f"  alpha: max |alpha| {num(s['max_abs_alpha_deg'], '.6g')} deg, final {num(s['final_alpha_deg'], '.6g')} deg, "
      f"t(1/e) {num(s['t_1e_s'], '.1f')} s, 1% settling {num(s['t_1pct_settle_s'], '.1f')} s")
print("  samples: " + ", ".join(f"{k} {v}" for k, v in sorted(s['samples_per_topic'].items())))
PY
echo "run.sh: run directory $out"
[ -z "$monitor_port" ] || echo "run.sh: to see it again: deploy/launch/monitor.sh --run $out [--listen 127.0.0.1:$monitor_port]"

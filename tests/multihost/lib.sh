# Sourced by tests/multihost/*.sh and tests/security/*.sh: <test>.sh BIN_DIR DOMAIN WORK_DIR.
# Real processes over real Fast DDS, each test on its own DDS domain and in its own work
# directory (ctest -j runs them side by side). On exit it stops whatever it started, runs
# the test's own clean-up (CLEANUP, e.g. removing network namespaces), and fails if a
# process or a Fast DDS shared-memory file of its own is left behind.
set -euo pipefail

[ $# -eq 3 ] || { echo "usage: $0 BIN_DIR DOMAIN WORK_DIR" >&2; exit 2; }
BIN="$1"
DOMAIN="$2"
WORK="$3"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
LAUNCH="$REPO/deploy/launch"
# The scenario of every test of these two directories (step_times.sh takes another).
SCENARIO="${GYROCOSIM_TEST_SCENARIO:-$HERE/scenarios/cross_hosts.yaml}"
TESTS_BIN="$(cd "$BIN/.." && pwd)/tests"      # gyro-intruder
export GYROCOSIM_BIN_DIR="$BIN"

rm -rf "$WORK"
mkdir -p "$WORK"
# Rendered secure profiles stay in the work directory, not in /tmp.
export GYROCOSIM_RUNTIME_DIR="$WORK/runtime"
SHM_TRACK="$WORK/shm-files"
: > "$SHM_TRACK"
ALL_PIDS=()     # every process this test started
declare -A PID  # name -> pid
declare -A CODE # name -> exit code (after wait_for)
CLEANUP=()      # commands run on exit, last first

# The gyrocosim programs and intruders running on this test's domain (also any that a
# crashed launcher left), found by their command line (one python3, not a process per
# /proc entry: this runs while the services do).
on_domain() {
  python3 - "$DOMAIN" <<'PY'
import os, sys
for pid in filter(str.isdigit, os.listdir("/proc")):
    try:
        argv = open("/proc/%s/cmdline" % pid, "rb").read().decode(errors="replace").split("\0")
    except OSError:
        continue
    if os.path.basename(argv[0]).startswith("gyro-") and any(
            a == "--domain" and b == sys.argv[1] for a, b in zip(argv, argv[1:])):
        print(pid)
PY
}

# fail, exited, stop_pids, new_run_id, same_tables, and the check on exit (finish).
source "$REPO/tests/lib/common.sh"

# start NAME LOG COMMAND...: in the background; its pid in PID[NAME].
start() {
  local name="$1" log="$2"
  shift 2
  "$@" > "$log" 2>&1 &
  PID[$name]=$!
  ALL_PIDS+=($!)
  shm_track "$SHM_TRACK" "$!"
}

# wait_for TIMEOUT_S NAME...: waits until these have exited, recording CODE[NAME]; fails on
# timeout. SAMPLE, if set, is a command run every tick while they run (checks, tracking).
SAMPLE=""
wait_for() {
  local timeout="$1" begin n running
  shift
  begin=$(date +%s)
  for n in "$@"; do unset "CODE[$n]"; done
  while :; do
    running=()
    for n in "$@"; do
      [ -n "${CODE[$n]:-}" ] && continue
      if exited "${PID[$n]}"; then
        local c=0
        wait "${PID[$n]}" || c=$?
        CODE[$n]=$c
      else
        running+=("${PID[$n]}")
      fi
    done
    [ ${#running[@]} -eq 0 ] && return 0
    shm_track "$SHM_TRACK" "${running[@]}"
    [ -z "$SAMPLE" ] || $SAMPLE
    [ $(($(date +%s) - begin)) -lt "$timeout" ] || fail "still running after ${timeout} s: $*"
    sleep 0.1
  done
}

# reference OUT_DIR: the single-process gyro-sim run of SCENARIO, the bit-exact reference.
reference() {
  "$BIN/gyro-sim" "$SCENARIO" --out "$1" > "$1.log" 2>&1 || fail "gyro-sim failed: $(cat "$1.log")"
}

# completed DIR: summary.json says the run completed and the logger received every step's record.
completed() {
  python3 - "$1/summary.json" <<'PY' || fail "$1/summary.json: not a complete run"
import json, sys
s = json.load(open(sys.argv[1]))
n = s["steps"] + 1
assert s["mode"] == "distributed" and s["status"] == "completed", s
assert s["samples_per_topic"] == {"records": n}, s
PY
}

# step_time DIR: wall_s / steps of the run, in milliseconds.
step_time() {
  python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print('%.3f' % (1e3 * s['wall_s'] / s['steps']))" \
    "$1/summary.json"
}

# cosim OUT_DIR RUN_ID [ENV=VALUE...]: starts the four services through their launch
# scripts (logger first, trajectory last), with these variables and the options in
# COSIM_ARGS; names them cosim-<service>.
COSIM_ARGS=()
cosim() {
  local out="$1" run_id="$2" s extra
  shift 2
  mkdir -p "$out/logs"
  for s in logger plant correction trajectory; do
    extra=()
    [ "$s" = logger ] && extra=(--out "$out")
    start "cosim-$s" "$out/logs/$s.log" env "$@" "$LAUNCH/$s.sh" "$SCENARIO" --domain "$DOMAIN" \
      --run-id "$run_id" "${extra[@]}" "${COSIM_ARGS[@]}"
  done
}

# cosim_ok OUT_DIR: every service of the last cosim exited 0.
cosim_ok() {
  local s
  for s in logger plant correction trajectory; do
    if [ "${CODE[cosim-$s]}" -ne 0 ]; then
      tail -n 20 "$1"/logs/*.log >&2
      fail "$s exited with ${CODE[cosim-$s]}"
    fi
  done
}

COSIM_NAMES=(cosim-logger cosim-plant cosim-correction cosim-trajectory)

# make_certs DIR: the security material of one deployment (deploy/security/make-certs.sh).
make_certs() {
  "$REPO/deploy/security/make-certs.sh" "$1" > "$1.log" 2>&1 || fail "make-certs.sh failed: $(cat "$1.log")"
}

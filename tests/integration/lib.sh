# Sourced by the integration tests: tests/integration/<test>.sh BIN_DIR DOMAIN WORK_DIR [ARGS...]
# (the test's own arguments are left in "$@").
# Real processes, started through deploy/launch/<service>.sh, over real Fast DDS on the
# loopback profile. Every test has its own DDS domain (so ctest -j can run them side by
# side) and its own work directory; on exit it stops whatever it started and fails if a
# process or a Fast DDS shared-memory file of its own is left behind.
set -euo pipefail

[ $# -ge 3 ] || { echo "usage: $0 BIN_DIR DOMAIN WORK_DIR [ARGS...]" >&2; exit 2; }
BIN="$1"
DOMAIN="$2"
WORK="$3"
shift 3
TESTS="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$TESTS/../.." && pwd)"
SCENARIOS="$TESTS/scenarios"
LAUNCH="$REPO/deploy/launch"
export GYROCOSIM_BIN_DIR="$BIN"
export GYROCOSIM_PROFILE=local
source "$LAUNCH/roles.sh"

rm -rf "$WORK"
mkdir -p "$WORK"
SHM_TRACK="$WORK/shm-files"
: > "$SHM_TRACK"
ALL_PIDS=()      # every process this test started
declare -A PID   # service -> pid of the current run
declare -A CODE  # service -> exit code of the current run
CLEANUP=()       # commands run on exit, last first

# The services running on this test's domain, also those deploy/run.sh started.
on_domain() {
  pgrep -f -- "/gyro-[a-z-]+ .*--domain $DOMAIN( |\$)" || true
}

# fail, exited, new_run_id, same_tables, and the check on exit (finish).
source "$REPO/tests/lib/common.sh"

# start SERVICE LOG ARGS...: one service through its launch script, in the background.
start() {
  local service="$1" log="$2"
  shift 2
  "$LAUNCH/$service.sh" "$@" > "$log" 2>&1 &
  PID[$service]=$!
  ALL_PIDS+=($!)
  shm_track "$SHM_TRACK" "$!"
}

# report_hung PID...: where each process of a run that does not end is (its threads' stacks
# where gdb is installed, else their kernel wait channels), so that a hang seen once in CI
# says where it was.
report_hung() {
  local p
  for p in "$@"; do
    echo "--- still running: $(tr '\0' ' ' < "/proc/$p/cmdline" 2>/dev/null)" >&2
    if command -v gdb > /dev/null; then
      timeout 20 gdb -q -batch -p "$p" -ex "thread apply all bt 12" 2>/dev/null |
        grep -E '^(Thread|#)' | head -n 150 >&2 || true
    else
      local t
      for t in /proc/"$p"/task/*; do echo "thread $(basename "$t"): $(cat "$t/comm" "$t/wchan" 2>/dev/null | tr '\n' ' ')" >&2; done
    fi
  done
}

# wait_all TIMEOUT_S: waits for every service in PID, recording CODE; fails on timeout.
wait_all() {
  local timeout="$1" begin s running
  begin=$(date +%s)
  CODE=()
  while :; do
    running=()
    for s in "${!PID[@]}"; do
      if [ -z "${CODE[$s]:-}" ]; then
        if exited "${PID[$s]}"; then
          local c=0
          wait "${PID[$s]}" || c=$?
          CODE[$s]=$c
        else
          running+=("${PID[$s]}")
        fi
      fi
    done
    [ ${#running[@]} -eq 0 ] && return 0
    shm_track "$SHM_TRACK" "${running[@]}"
    if [ $(($(date +%s) - begin)) -ge "$timeout" ]; then
      report_hung "${running[@]}"
      fail "services still running after ${timeout} s: ${!PID[*]}"
    fi
    sleep 0.1
  done
}

# distributed SCENARIO OUT_DIR "SERVICE[:DELAY_S] ..." : one distributed run, the
# services started in the given order (each after its delay); all must exit 0.
distributed() {
  local scenario="$1" out="$2" order="$3" run_id item s delay
  run_id="$(new_run_id)"
  mkdir -p "$out/logs"
  PID=()
  for item in $order; do
    s="${item%%:*}"
    delay=0
    [ "$item" != "$s" ] && delay="${item#*:}"
    sleep "$delay"
    local extra=()
    [ "$s" = logger ] && extra=(--out "$out")
    start "$s" "$out/logs/$s.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  done
  wait_all 120
  for s in "${!CODE[@]}"; do
    if [ "${CODE[$s]}" -ne 0 ]; then
      tail -n 20 "$out"/logs/*.log >&2
      fail "$s exited with ${CODE[$s]} (order: $order)"
    fi
  done
}

# rows DIR: the number of data rows of each table (all four must agree).
rows() {
  local n f
  n=$(($(wc -l < "$1/truth.csv") - 1))
  for f in measurements.csv torques.csv vehicle.csv; do
    [ $(($(wc -l < "$1/$f") - 1)) -eq "$n" ] || fail "$1/$f does not have $n rows"
  done
  echo "$n"
}

# pid_of SERVICE: the process of gyro-SERVICE on this test's domain (empty if none).
pid_of() {
  pgrep -f -- "^[^ ]*/gyro-$1 .*--domain $DOMAIN( |\$)" | head -n 1 || true
}

# wait_rows FILE N TIMEOUT_S: waits until FILE has at least N data rows; fails on timeout.
wait_rows() {
  local file="$1" n="$2" timeout="$3" t
  for t in $(seq $((timeout * 20))); do
    [ -f "$file" ] && [ $(($(wc -l < "$file") - 1)) -ge "$n" ] && return 0
    sleep 0.05
  done
  fail "$file did not reach $n rows within $timeout s"
}

# check_tables RUN_DIR REFERENCE_DIR [verify_tables.py options]: the run's tables are
# valid (complete rows, consecutive steps from 0, finite numbers) and a prefix of the
# reference run's, byte for byte (see verify_tables.py).
check_tables() {
  python3 "$TESTS/verify_tables.py" "$@" || fail "the tables of $1 are not valid (see above)"
}

# edit_scenario SRC DST "OLD=>NEW"...: DST = SRC with each text replacement applied;
# each OLD must occur exactly once.
edit_scenario() {
  local src="$1" dst="$2"
  shift 2
  python3 - "$src" "$dst" "$@" <<'PY' || fail "could not derive $2 from $1"
import sys
src, dst, *edits = sys.argv[1:]
text = open(src).read()
for e in edits:
    old, new = e.split("=>", 1)
    assert text.count(old) == 1, f"'{old}' occurs {text.count(old)} times in {src}"
    text = text.replace(old, new)
open(dst, "w").write(text)
PY
}

# start_run OUT SCENARIO RUN_ID: the services of one run on this domain (logs in
# OUT/logs, the logger's tables in OUT), in the order of GYROCOSIM_ROLES (roles.sh).
start_run() {
  local out="$1" scenario="$2" run_id="$3" s extra
  mkdir -p "$out/logs"
  PID=()
  for s in "${GYROCOSIM_ROLES[@]}"; do
    extra=()
    [ "$s" = logger ] && extra=(--out "$out")
    start "$s" "$out/logs/$s.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  done
}

# clean_run_shm: after a run whose services were killed or stopped on a failure, removes
# the /dev/shm files of this test that nobody uses any more, as deploy/run.sh does after
# every run (only the run's own files: see clean_shm there); fails if any stays. Fast DDS
# leaves the files of a killed participant, and now and then port files when several
# participants go away at the same moment; left on the domain, a port file can even
# hand a stale message of the last run to the next participant that opens it.
clean_run_shm() {
  local left
  left="$(shm_leftovers "$SHM_TRACK" "$DOMAIN")"
  [ -z "$left" ] && return 0
  echo "removing $(wc -l <<< "$left") /dev/shm file(s) left by the stopped services"
  rm -f $left
  left="$(shm_leftovers "$SHM_TRACK" "$DOMAIN")"
  [ -z "$left" ] || fail "could not remove: $left"
}

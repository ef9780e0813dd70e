#!/usr/bin/env bash
# Text from the wire reaches a log or a terminal only escaped (issue 19). A participant
# without security (gyro-intruder) publishes into a run's partition a copy of a member's
# Status whose strings are escape sequences and control bytes (clear screen, a terminal
# title, bell, CR LF and a fake log line, DEL):
# 1. protocol version 99 with such an instance: every service refuses it and stops, naming
#    the sender with its instance escaped (\xNN); gyro-tap watching the status topic reports
#    the bad sample, escaped too;
# 2. the logger's own Status with state FAILED and such a message, in a run whose correction
#    computer is gyro-standalone-correction: every service stops naming the failure, the
#    message escaped, summary.json's error too.
# In both, no raw control byte (other than tab and newline) in any log, the tap's included.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

INTRUDER="$BIN/../tests/gyro-intruder"
[ -x "$INTRUDER" ] || fail "$INTRUDER not built"
scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: 8"
escaped_instance='gyro-\x1b[2J\x1b]0;owned\x07\x0d\x0aFAKE: ok\x7f\x01\x1b[31m@evil:1'

# intrude RUN_ID LOG ARGS...: gyro-intruder (no security) in the run's partition.
intrude() {
  local run_id="$1" log="$2" c=0
  shift 2
  FASTRTPS_DEFAULT_PROFILES_FILE="$REPO/deploy/profiles/local.xml" "$INTRUDER" --domain "$DOMAIN" \
    --run-id "$run_id" --duration 30 "$@" > "$log" 2>&1 || c=$?
  sed 's/^/  intruder: /' "$log"
  [ "$c" -eq 0 ] || fail "gyro-intruder $* exited with $c"
}
# clean DIR: no raw control byte (tab and newline allowed) in DIR's logs.
clean() {
  local f bad
  for f in "$1"/*.log "$1"/logs/*.log; do
    [ -e "$f" ] || continue
    bad="$(LC_ALL=C grep -naP '[\x00-\x08\x0b-\x1f\x7f]' "$f" | head -n 3 | cat -v)" || true
    [ -z "$bad" ] || fail "$f holds raw control characters (shown by cat -v): $bad"
  done
}
# stopped_naming DIR TEXT ESCAPED: every member exited 1 or 2 and a line of its log holds
# TEXT and ESCAPED (a service that passes on another's reason escapes it once more: \\x1b).
stopped_naming() {
  local dir="$1" text="$2" escaped="$3" s
  for s in "${GYROCOSIM_ROLES[@]}"; do
    [ "${CODE[$s]}" -eq 1 ] || [ "${CODE[$s]}" -eq 2 ] ||
      fail "$s exited with ${CODE[$s]}, expected 1 or 2 (stopped): $(cat -v "$dir/logs/$s.log" | tail -n 3)"
    grep -F -- "$text" "$dir/logs/$s.log" | grep -qF -- "$escaped" ||
      fail "$s does not say '$text' naming '$escaped': $(cat -v "$dir/logs/$s.log" | tail -n 3)"
  done
}

# --- 1. a refusal naming a hostile instance; gyro-tap watching ---------------------------
out="$WORK/refusal"
run_id="$(new_run_id)"
start_run "$out" "$scenario" "$run_id"
"$LAUNCH/tap.sh" --domain "$DOMAIN" --run-id "$run_id" --topic status --duration 60 > "$out/tap.log" 2>&1 &
tap_pid=$!  # not in PID: wait_all waits for the run's services only
ALL_PIDS+=($!)
wait_rows "$out/truth.csv" 50 60
intrude "$run_id" "$WORK/intruder-version.log" --status-malformed version-control
wait_all 120
kill -TERM "$tap_pid" 2>/dev/null || true
wait "$tap_pid" || true
clean_run_shm
clean "$out"
stopped_naming "$out" "speaks protocol version 99" 'x1b[2J\'
grep -qF -- "($escaped_instance) speaks protocol version 99" "$out"/logs/*.log || fail "no service names the instance escaped once"
grep -qF -- "$escaped_instance" "$out/tap.log" || fail "gyro-tap did not report the sample, escaped: $(cat -v "$out/tap.log" | tail -n 5)"
grep -m 1 -hF -- "speaks protocol version 99" "$out/logs/plant.log" | sed 's/^/  /'
echo "a hostile instance in a refusal: every service names it escaped; so does gyro-tap; no raw control byte in any log"

# --- 2. a forged failure with a hostile message; the standalone correction computer -------
out="$WORK/failure"
run_id="$(new_run_id)"
mkdir -p "$out/logs"
PID=()
start logger "$out/logs/logger.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" --out "$out"
start plant "$out/logs/plant.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id"
FASTRTPS_DEFAULT_PROFILES_FILE="$REPO/deploy/profiles/local.xml" \
  "$BIN/gyro-standalone-correction" "$scenario" --domain "$DOMAIN" --run-id "$run_id" > "$out/logs/correction.log" 2>&1 &
PID[correction]=$!
ALL_PIDS+=($!)
shm_track "$SHM_TRACK" "$!"
start trajectory "$out/logs/trajectory.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id"
wait_rows "$out/truth.csv" 50 60
intrude "$run_id" "$WORK/intruder-failed.log" --status-malformed failed-control --spoof
wait_all 120
clean_run_shm
clean "$out"
# Each names it as it heard it first: from the logger (escaped once), or passed on by a peer
# that heard it first (escaped once more: \\x1b); never raw (clean, above).
for s in plant trajectory correction; do
  grep -F -- 'forged \' "$out/logs/$s.log" | grep -qF -- 'x1b[2J\' ||
    fail "$s does not name the forged failure, escaped: $(cat -v "$out/logs/$s.log" | tail -n 3)"
done
python3 - "$out/summary.json" <<'PY' || fail "summary.json: the error is not the escaped message"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "failed", s["status"]
# The logger has it from a peer that passed it on: escaped once more (\\x1b).
assert "forged " in s["error"] and "x1b[2J" in s["error"], s["error"]
assert not any(ord(c) < 0x20 or ord(c) == 0x7f for c in s["error"]), s["error"]
PY
for s in "${GYROCOSIM_ROLES[@]}"; do
  [ "${CODE[$s]}" -eq 1 ] || [ "${CODE[$s]}" -eq 2 ] || fail "$s exited with ${CODE[$s]}, expected 1 or 2"
done
grep -m 1 -hF -- 'forged \' "$out/logs/plant.log" | sed 's/^/  /'
echo "a forged failure with a hostile message: every service, the standalone one too, and summary.json name it escaped"

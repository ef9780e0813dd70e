#!/usr/bin/env bash
# Nothing from the wire is trusted: malformed Status samples published mid-run into the
# run's own partition by gyro-intruder (tests/security/intruder.cpp, --status-malformed),
# each from a writer of its own, a copy of the logger's Status with one field broken:
# role 7, state 42, step -5 and 10^12 (each also under the logger's own instance name,
# --spoof), an empty instance, an instance full of escape sequences and control bytes.
# Every service ignores them with a warning naming the topic and the value, never crashes
# (ASan + UBSan too: label integration), writes no raw control byte to its log, and the run
# completes with gyro-sim's tables bit for bit. Then, in a second run, a Status with the run
# id of another run in this run's partition: ignored the same way, or the run stops with an
# error naming both run ids; either is accepted, a clear message is required.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

INTRUDER="$BIN/../tests/gyro-intruder"
[ -x "$INTRUDER" ] || fail "$INTRUDER not built"
scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: 8"   # 22.5 s
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"

# intrude RUN_ID LOG ARGS...: gyro-intruder in the run's partition; fails unless it sent
# every sample (the run's four status readers matched each of its writers).
intrude() {
  local run_id="$1" log="$2" p c=0
  shift 2
  # With the services' profile (GYROCOSIM_PROFILE, as the launch scripts resolve it).
  (source "$LAUNCH/common.sh" && gyrocosim_profile_setup intruder &&
    exec "$INTRUDER" --domain "$DOMAIN" --run-id "$run_id" --duration 30 "$@") > "$log" 2>&1 &
  p=$!
  ALL_PIDS+=($p)
  shm_track "$SHM_TRACK" "$p"
  wait "$p" || c=$?
  sed 's/^/  intruder: /' "$log"
  [ "$c" -eq 0 ] || fail "gyro-intruder $* exited with $c"
}

# No raw control byte (ESC, BEL, CR, ...; tab and newline are fine) in the services' logs.
clean_logs() {
  local f bad
  for f in "$1"/logs/*.log; do
    bad="$(LC_ALL=C grep -naP '[\x00-\x08\x0b-\x1f\x7f]' "$f" | head -n 3 | cat -v)" || true
    [ -z "$bad" ] || fail "$f holds raw control characters (shown by cat -v): $bad"
  done
}

# --- 1. malformed fields: ignored, the run completes unchanged ----------------------------
out="$WORK/run"
run_id="$(new_run_id)"
start_run "$out" "$scenario" "$run_id"
wait_rows "$out/truth.csv" 100 60
kinds=role,state,step-negative,step-huge,instance-empty,instance-control
intrude "$run_id" "$WORK/intruder-own.log" --status-malformed "$kinds"
intrude "$run_id" "$WORK/intruder-spoof.log" --status-malformed role,state,step-negative,step-huge --spoof
exited "${PID[logger]}" && fail "the run ended before every malformed sample was sent: not mid-run (slow machine?)"
[ "$(cat "$WORK"/intruder-{own,spoof}.log | grep -c '^sent .* acknowledged=1$')" -eq 10 ] ||
  fail "not every malformed sample was acknowledged by the run's status readers"
wait_all 120
for s in "${GYROCOSIM_ROLES[@]}"; do
  [ "${CODE[$s]}" -eq 0 ] || fail "$s exited with ${CODE[$s]}: $(cat -v "$out/logs/$s.log")"
done
clean_logs "$out"
# Every service warned of each malformed sample, naming the topic and the value (the first
# four kinds twice: from the intruder's own instance and from the logger's, spoofed).
for s in "${GYROCOSIM_ROLES[@]}"; do
  warnings="$(grep "warning: topic 'gyrocosim/status': ignoring a sample of" "$out/logs/$s.log")" || true
  for expect in "2|unknown role 7 (" "2|unknown state 42 (" "2|step -5 (" "2|step 1000000000000 (" \
                "1|instance '' of 0 characters" "1|outside printable ASCII"; do
    n="$(grep -cF -- "${expect#*|}" <<< "$warnings")" || true
    [ "$n" -eq "${expect%%|*}" ] ||
      fail "$s warned $n time(s) of '${expect#*|}', expected ${expect%%|*}: $(cat -v "$out/logs/$s.log")"
  done
done
grep -h "warning" "$out/logs/plant.log" | sed 's/^/  /'
same_tables "$WORK/local" "$out"
echo "malformed fields: every service ignored them with a warning; the run completed with gyro-sim's tables"

# --- 2. the run id of another run, in this run's partition ---------------------------------
out="$WORK/run-id"
run_id="$(new_run_id)"
start_run "$out" "$scenario" "$run_id"
ours="$(printf '0x%x' "$run_id")"
theirs="$(python3 -c 'import sys; print(hex((int(sys.argv[1]) + 1) % 2**64))' "$run_id")"
wait_rows "$out/truth.csv" 100 60
intrude "$run_id" "$WORK/intruder-run-id.log" --status-malformed run-id
wait_all 120
clean_run_shm
clean_logs "$out"
line="$(grep -h -- "$theirs" "$out"/logs/*.log | grep -m 1 -- "$ours")" ||
  fail "no service names both run ids ($ours, $theirs): $(cat -v "$out"/logs/*.log)"
failed=""
for s in "${GYROCOSIM_ROLES[@]}"; do [ "${CODE[$s]}" -eq 0 ] || failed="$failed $s:${CODE[$s]}"; done
if [ -z "$failed" ]; then
  same_tables "$WORK/local" "$out"
  echo "another run's id: ignored ($line); the run completed with gyro-sim's tables"
else
  for s in "${GYROCOSIM_ROLES[@]}"; do
    [ "${CODE[$s]}" -eq 1 ] || [ "${CODE[$s]}" -eq 2 ] || fail "$s exited with ${CODE[$s]}, expected 0 (ignored) or 1/2 (stopped)"
  done
  check_tables "$out" "$WORK/local" --status failed --min-rows 100
  echo "another run's id: the run stopped (exit codes$failed): $line"
fi

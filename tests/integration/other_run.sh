#!/usr/bin/env bash
# A service of another run (another --run-id, same domain) appearing in a running
# co-simulation, here a correction computer that would publish torques: its samples must
# not be mixed in. Decision (README): runs are isolated by domain; another run on the
# domain stops this one with an error naming both run ids (its endpoints match this
# run's, so it could not be ignored safely). Checks that every service exits non-zero
# naming the other run, that the intruder refuses too, that the logger's tables are
# valid, gyro-sim's up to the stop and hold every sample received, and that a sample
# stamped with another run id is refused on receipt (fault injection, bad_samples.sh).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: 20"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
out="$WORK/run"
mkdir -p "$out/logs"
run_id=$((RANDOM * 32768 + RANDOM + 1))   # small enough for the shell's printf
other_id=$((run_id + 1))
start_run "$out" "$scenario" "$run_id"
wait_rows "$out/truth.csv" 300 60
PID[intruder]=""
"$LAUNCH/correction.sh" "$scenario" --domain "$DOMAIN" --run-id "$other_id" > "$WORK/intruder.log" 2>&1 &
PID[intruder]=$!
ALL_PIDS+=($!)
shm_track "$SHM_TRACK" "$!"
wait_all 60
clean_run_shm
ours="$(printf '0x%x' "$run_id")"
theirs="$(printf '0x%x' "$other_id")"
echo "intruder: $(cat "$WORK/intruder.log")"
[ "${CODE[intruder]}" -ne 0 ] || fail "the correction computer of run $theirs exited 0"
grep -q "refused service [a-z]* (gyro-[a-z]*@[^)]*): it belongs to run $ours, this service to run $theirs" \
  "$WORK/intruder.log" || fail "the intruder does not name the run it refused"
for s in trajectory plant correction logger; do
  line="$(tr '\r' '\n' < "$out/logs/$s.log" | grep -m 1 "refused service")" ||
    fail "$s does not report the other run: $(cat "$out/logs/$s.log")"
  echo "  $s (exit ${CODE[$s]}): $line"
  [ "${CODE[$s]}" -eq 1 ] || [ "${CODE[$s]}" -eq 2 ] || fail "$s exited with ${CODE[$s]}, expected 1 or 2"
  [[ "$line" == *"of run $theirs"* || "$line" == *"belongs to run $theirs"* || "$line" == *"to run $theirs"* ]] ||
    fail "$s does not name run $theirs"
done
# The services that saw the intruder themselves name it; at least one did.
grep -q "refused service correction (gyro-correction@[^)]*): it belongs to run $theirs, this service to run $ours" \
  "$out"/logs/*.log || fail "no service of the run named the intruding correction computer and its run"
check_tables "$out" "$WORK/local" --status failed --min-rows 300
echo "the run stopped at the intruder of run $theirs, naming it; nothing of it was recorded"

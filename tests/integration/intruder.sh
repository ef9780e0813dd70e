#!/usr/bin/env bash
# A second instance of a service joining a running co-simulation (same run id and
# domain) is refused, not mixed in: a second correction computer, a second trajectory
# (it needs no input, so it would publish at once) and a second logger each refuse to
# join (exit 1, naming the instance that has the role, or the run under way) and record
# nothing; a second logger with the same --out is refused by the directory lock before
# it could truncate a file. The running services ignore them (and discard any sample of
# a writer that is not a member of the run), and the run completes with gyro-sim's
# tables, bit for bit.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: 20"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
out="$WORK/run"
run_id="$(new_run_id)"
start_run "$out" "$scenario" "$run_id"
wait_rows "$out/truth.csv" 300 60
# One after the other (each would also see the other as a second instance).
declare -A intruder_code
for s in correction trajectory logger logger-same-dir; do
  extra=()
  [ "$s" = logger ] && extra=(--out "$WORK/intruder-out")
  [ "$s" = logger-same-dir ] && extra=(--out "$out")
  "$LAUNCH/${s%-same-dir}.sh" "$scenario" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}" \
    > "$WORK/intruder-$s.log" 2>&1 &
  p=$!
  ALL_PIDS+=($p)
  shm_track "$SHM_TRACK" "$p"
  c=0
  wait "$p" || c=$?
  intruder_code[$s]=$c
done
wait_all 120
clean_run_shm
for s in correction trajectory logger logger-same-dir; do
  log="$WORK/intruder-$s.log"
  echo "second $s: $(cat "$log")"
  [ "${intruder_code[$s]}" -eq 1 ] || fail "the second $s exited with ${intruder_code[$s]}, expected 1"
  if [ "$s" = logger-same-dir ]; then
    grep -qF "$out: another gyro-logger is writing this run directory" "$log" ||
      fail "the second logger with the same --out was not refused by the directory lock"
  else
    # It sees the instance that has the role, or (if discovery showed it the others first)
    # that the run is under way; a second logger that got past both finds step 0 gone.
    grep -q "another $s service (gyro-$s@[^)]*) already takes part in run 0x[0-9a-f]* on domain $DOMAIN: this one (gyro-$s@[^)]*) refuses to join" "$log" ||
      grep -q "run 0x[0-9a-f]* on domain $DOMAIN is already under way (.*): this $s service (gyro-$s@[^)]*) refuses to join" "$log" ||
      { [ "$s" = logger ] && grep -q "expected step 0, received step [1-9][0-9]* .*joined a run already under way" "$log"; } ||
      fail "the second $s does not say why it refuses to join"
  fi
done
# A second logger that got past start-up (discovery showed it the others before the
# logger that has the role) finds step 0 long gone: at most the header rows in its own directory.
for f in "$WORK"/intruder-out/*.csv; do
  [ -e "$f" ] || continue
  [ "$(wc -l < "$f")" -le 1 ] || fail "the refused logger recorded rows in $f"
done
for s in trajectory plant correction logger; do
  [ "${CODE[$s]}" -eq 0 ] || fail "$s exited with ${CODE[$s]}: $(cat "$out/logs/$s.log")"
done
# (Whether the running services saw an intruder's status at all depends on how fast it
# refused: nothing to require there.)
grep -h "warning:" "$out"/logs/*.log | sort | uniq -c || true
same_tables "$WORK/local" "$out"
echo "both intruders refused; the run completed with gyro-sim's tables"

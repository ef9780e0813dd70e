#!/usr/bin/env bash
# The logger flushes its files whenever it waits: with the correction computer hung
# (SIGSTOP) the loop stops, the logger catches up and waits for torques; killed then
# (SIGKILL, before the others notice the hang), it must have every row it received on
# disk: vehicle, measurements and truth up to the step k the plant published last,
# torques up to k - 1 (the last the correction published). Without the flush on idle the
# tables would end at the last 32-step progress report. All rows valid and gyro-sim's.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/flight_long.yaml"   # fast pace, cosim.liveliness_timeout 2 s
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
out="$WORK/run"
run_id="$(new_run_id)"
start_run "$out" "$scenario" "$run_id"
wait_rows "$out/truth.csv" 1000 60
kill -STOP "${PID[correction]}"
sleep 0.8   # the loop stops; the lease (2 s) has not run out yet
kill -KILL "${PID[logger]}"
kill -KILL "${PID[correction]}"
wait_all 30
clean_run_shm
[ "${CODE[logger]}" -eq 137 ] || fail "the logger exited with ${CODE[logger]}, expected 137 (SIGKILL)"
for s in plant trajectory; do
  [ "${CODE[$s]}" -eq 2 ] || fail "$s exited with ${CODE[$s]}, expected 2: $(cat "$out/logs/$s.log")"
done
check_tables "$out" "$WORK/local"
declare -A last
for t in vehicle measurements truth torques; do last[$t]=$(($(wc -l < "$out/$t.csv") - 2)); done
echo "last step on disk: vehicle ${last[vehicle]}, measurements ${last[measurements]}, truth ${last[truth]}," \
     "torques ${last[torques]}"
k=${last[truth]}
[ "${last[vehicle]}" -eq "$k" ] && [ "${last[measurements]}" -eq "$k" ] && [ "${last[torques]}" -eq $((k - 1)) ] ||
  fail "the killed logger did not have every row it had received on disk (expected vehicle, measurements," \
       "truth at step k and torques at k - 1)"

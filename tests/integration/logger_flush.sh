#!/usr/bin/env bash
# The logger flushes its files whenever it waits. The correction computer, alive, stops
# answering at step N (the test-only GYROCOSIM_TEST_CORRUPT=torques:N:withhold: it sends
# no torques from N on), so the loop stops there: the plant's last record is that of step
# N - 1 (sent after its measurement of N), and the logger catches up and waits for the
# record of N; killed then (SIGKILL, before the others notice: lease 2 s), it must have
# on disk every row it received: all four tables up to step N - 1. Without the flush on
# idle the tables would end at the last 32-step progress report or 64-row batch. All rows valid and gyro-sim's; the plant names N - 1 as the
# last step it completed.
# (A SIGSTOPped peer is no good here: the logger's sends to it can stall for ~1 s in Fast
# DDS 2.9.1's shared-memory port lock, if the stop caught that peer holding it, and its
# own write of one sample to two readers may be cut between them; the fault_stop_* tests
# cover SIGSTOP.)
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/flight_long.yaml"   # fast pace, cosim.liveliness_timeout 2 s
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
n=1200
out="$WORK/run"
mkdir -p "$out/logs"
run_id="$(new_run_id)"
for s in logger plant correction trajectory; do
  extra=()
  [ "$s" = logger ] && extra=(--out "$out")
  [ "$s" = correction ] && export GYROCOSIM_TEST_CORRUPT="torques:$n:withhold"
  start "$s" "$out/logs/$s.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  unset GYROCOSIM_TEST_CORRUPT
done
for t in $(seq 1200); do   # up to 60 s
  grep -q "sending nothing more on topic 'gyrocosim/torques' from step $n" "$out/logs/correction.log" && break
  sleep 0.05
done
grep -q "sending nothing more" "$out/logs/correction.log" || fail "the correction never reached step $n"
sleep 0.8   # the logger catches up and waits; the lease (2 s) has not run out yet
kill -KILL "${PID[logger]}"
kill -KILL "${PID[correction]}"
wait_all 30
clean_run_shm
[ "${CODE[logger]}" -eq 137 ] || fail "the logger exited with ${CODE[logger]}, expected 137 (SIGKILL)"
for s in plant trajectory; do
  [ "${CODE[$s]}" -eq 2 ] || fail "$s exited with ${CODE[$s]}, expected 2: $(cat "$out/logs/$s.log")"
done
grep -q "completed every step up to $((n - 1)))" "$out/logs/plant.log" ||
  fail "the plant did not stop at step $((n - 1)): $(cat "$out/logs/plant.log")"
check_tables "$out" "$WORK/local"
declare -A last
for t in vehicle measurements truth torques; do last[$t]=$(($(wc -l < "$out/$t.csv") - 2)); done
echo "last step on disk: vehicle ${last[vehicle]}, measurements ${last[measurements]}, truth ${last[truth]}," \
     "torques ${last[torques]}"
[ "${last[vehicle]}" -eq $((n - 1)) ] && [ "${last[measurements]}" -eq $((n - 1)) ] &&
  [ "${last[truth]}" -eq $((n - 1)) ] && [ "${last[torques]}" -eq $((n - 1)) ] ||
  fail "the killed logger did not have every row it had received on disk (expected every table at step $((n - 1)))"

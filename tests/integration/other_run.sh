#!/usr/bin/env bash
# A service of another run (another --run-id, same domain) started in the middle of a
# running co-simulation, here a correction computer that would publish torques. Runs share
# a domain (README, "QoS and transport"): each run's endpoints live in the partition of
# its run id, so the two never match. The run is never disturbed (it completes, its files
# equal gyro-sim's bit for bit, no service names the other run), and the intruder, alone
# in its partition, fails at its peer timeout naming the services it never saw.
# A sample stamped with another run id that still reached a reader is refused on receipt:
# bad_samples.sh (fault injection, "refused a sample of run ...").
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: 10"   # 18 s
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
out="$WORK/run"
run_id="$(new_run_id)"
other_id="$(new_run_id)"
start_run "$out" "$scenario" "$run_id"
wait_rows "$out/truth.csv" 100 60
ours="$(printf '0x%x' "$run_id")"
theirs="$(printf '0x%x' "$other_id")"
intruder_log="$WORK/intruder.log"
"$LAUNCH/correction.sh" "$scenario" --domain "$DOMAIN" --run-id "$other_id" --peer-timeout 3 > "$intruder_log" 2>&1 &
intruder=$!
ALL_PIDS+=($intruder)
shm_track "$SHM_TRACK" "$intruder"
code=0
wait "$intruder" || code=$?
# The intruder's whole life was inside the run: otherwise it proved nothing.
exited "${PID[logger]}" && fail "the run ended before the intruder did: it was not mid-run (slow machine?)"
echo "intruder (exit $code): $(cat "$intruder_log")"
[ "$code" -eq 1 ] || fail "the correction computer of run $theirs exited with $code, expected 1"
line="$(grep -m 1 "missing service(s)" "$intruder_log")" || fail "the intruder does not name the services it missed"
for s in trajectory plant logger; do
  [[ "$line" == *"$s"* ]] || fail "the intruder does not name the missing $s: $line"
done
[[ "$line" == *"$theirs"* ]] || fail "the intruder does not name its run $theirs: $line"
wait_all 120
clean_run_shm
for s in "${GYROCOSIM_ROLES[@]}"; do
  [ "${CODE[$s]}" -eq 0 ] || fail "$s exited with ${CODE[$s]}: $(cat "$out/logs/$s.log")"
  ! grep -n "$theirs" "$out/logs/$s.log" || fail "$s heard of the intruder's run $theirs"
done
same_tables "$WORK/local" "$out"
echo "the intruder of run $theirs never reached run $ours, which completed with gyro-sim's tables"

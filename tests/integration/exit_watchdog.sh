#!/usr/bin/env bash
# The exit watchdog (services/dds/include/gyrocosim/dds/exit.hpp): a service whose way out
# hangs exits 15 s after it knew it was stopping, with the code it was going to return,
# saying so, and what the run recorded stays on disk. The hang is made with the TEST ONLY
# hook GYROCOSIM_TEST_HANG_STOP=1 (once it has published why it stops, where it waits
# for the acknowledgements: where the plant of integration.singular hung in CI) in the
# plant, which fails at step 1 (a singularity: its own failure, exit 1), and in the
# logger, which stops because of it (exit 2; armed when it learned of the failure, before
# its drain, its summary and the deletion of its readers).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/plant_singular.yaml"
expected="gyrosphere singular: |cos(beta)|"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || true

out="$WORK/dds"
run_id="$(new_run_id)"
mkdir -p "$out/logs"
PID=()
begin=$(date +%s%N)
GYROCOSIM_TEST_HANG_STOP=1 start logger "$out/logs/logger.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" \
  --out "$out"
GYROCOSIM_TEST_HANG_STOP=1 start plant "$out/logs/plant.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id"
start correction "$out/logs/correction.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id"
start trajectory "$out/logs/trajectory.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id"
wait_all 60
elapsed_ms=$((($(date +%s%N) - begin) / 1000000))
clean_run_shm
cat "$out"/logs/*.log

declare -A want=([plant]=1 [logger]=2 [correction]=2 [trajectory]=2)
for s in plant logger correction trajectory; do
  [ "${CODE[$s]}" -eq "${want[$s]}" ] || fail "$s exited with ${CODE[$s]}, expected ${want[$s]}"
  grep -qF "$expected" "$out/logs/$s.log" || fail "$s does not name the plant's failure"
done
for s in plant logger; do
  grep -qF "TEST ONLY (GYROCOSIM_TEST_HANG_STOP): hanging on the way out" "$out/logs/$s.log" ||
    fail "the hook did not hang the $s"
  grep -qF "gyro-$s: warning: stopping did not end within 15 s (the last deliveries or the Fast DDS teardown hung); exiting (${want[$s]}) without waiting any more" \
    "$out/logs/$s.log" || fail "the $s's watchdog did not say why it exited"
done
for s in correction trajectory; do
  ! grep -q "stopping did not end" "$out/logs/$s.log" || fail "the $s's watchdog fired without a hang"
done
# The logger's record was complete before it hung: the summary says failed, every row is
# valid and gyro-sim's.
check_tables "$out" "$WORK/local" --status failed --common-prefix
[ "$elapsed_ms" -ge 15000 ] && [ "$elapsed_ms" -le 40000 ] ||
  fail "the run ended after $elapsed_ms ms, expected the 15 s of the watchdog and a few seconds"
echo "exit watchdog: plant exit 1, logger exit 2, after $elapsed_ms ms"

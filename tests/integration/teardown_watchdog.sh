#!/usr/bin/env bash
# The teardown watchdog: a service whose Fast DDS teardown does not end (simulated with the
# TEST ONLY hook GYROCOSIM_TEST_HANG_TEARDOWN=1: it stops before deleting its participant)
# exits 10 s later with the code it was going to return, saying so. Here the plant alone,
# which gives up at start-up after --peer-timeout 2 (exit 1).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/flight_short.yaml"
begin=$(date +%s%N)
GYROCOSIM_TEST_HANG_TEARDOWN=1 start plant "$WORK/plant.log" "$scenario" --domain "$DOMAIN" \
  --run-id "$(new_run_id)" --peer-timeout 2
wait_all 60
elapsed_ms=$((($(date +%s%N) - begin) / 1000000))
clean_run_shm
cat "$WORK/plant.log"
[ "${CODE[plant]}" -eq 1 ] || fail "the plant exited with ${CODE[plant]}, expected 1 (its start-up failure)"
grep -q "TEST ONLY (GYROCOSIM_TEST_HANG_TEARDOWN)" "$WORK/plant.log" || fail "the hook did not hang the teardown"
grep -q "gyro-plant: warning: the Fast DDS teardown did not end within 10 s; exiting (1) without it" "$WORK/plant.log" ||
  fail "the watchdog did not say why it exited"
[ "$elapsed_ms" -ge 12000 ] && [ "$elapsed_ms" -le 30000 ] ||
  fail "the plant exited after $elapsed_ms ms, expected the 2 s peer timeout + the 10 s watchdog"
echo "teardown watchdog: exit 1 after $elapsed_ms ms"

#!/usr/bin/env bash
# A bad sample mid-run (injected with the test-only GYROCOSIM_TEST_CORRUPT in the sending
# service, after its own checks): a NaN or infinite torque, measurement, vehicle,
# instruments or truth value, a step that jumps or goes back, another run id. The
# receiving service stops with an error naming the topic, the step and the field (exit
# 1), the others stop because of it (exit 1 or 2, quoting it), and the logger's tables
# hold every valid sample it received, no NaN, gyro-sim's rows.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/flight_short.yaml"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"

# sender|corruption|receiver|expected message
cases=(
  "correction|torques:300:m_z=nan|plant|topic 'gyrocosim/torques', step 300: field 'm_z' is nan (received)"
  "plant|measurements:300:beta=inf|correction|topic 'gyrocosim/measurements', step 300: field 'beta' is inf (received)"
  "trajectory|vehicle:300:vn=-inf|plant|topic 'gyrocosim/vehicle', step 300: field 'vn' is -inf (received)"
  "trajectory|instruments:300:lat=nan|correction|topic 'gyrocosim/instruments', step 300: field 'lat' is nan (received)"
  "plant|records:300:truth_alpha=nan|logger|topic 'gyrocosim/records', step 300: field 'truth_alpha' is nan (received)"
  "correction|torques:300:step=302|plant|topic 'gyrocosim/torques': expected step 300, received step 302 (steps went missing)"
  "correction|torques:300:step=299|plant|topic 'gyrocosim/torques': expected step 300, received step 299 (a step went back or came twice)"
  "correction|torques:300:run_id=4242|plant|topic 'gyrocosim/torques': refused a sample of run 0x1092"
)
n=0
for c in "${cases[@]}"; do
  IFS='|' read -r sender corruption receiver expected <<< "$c"
  n=$((n + 1))
  out="$WORK/case-$n"
  mkdir -p "$out/logs"
  run_id="$(new_run_id)"
  PID=()
  for s in logger plant correction trajectory; do
    extra=()
    [ "$s" = logger ] && extra=(--out "$out")
    if [ "$s" = "$sender" ]; then export GYROCOSIM_TEST_CORRUPT="$corruption"; fi
    start "$s" "$out/logs/$s.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
    unset GYROCOSIM_TEST_CORRUPT
  done
  wait_all 120
  clean_run_shm
  grep -q "TEST ONLY (GYROCOSIM_TEST_CORRUPT): sending a corrupted sample" "$out/logs/$sender.log" ||
    fail "$corruption: $sender did not corrupt the sample: $(cat "$out/logs/$sender.log")"
  [ "${CODE[$receiver]}" -eq 1 ] || fail "$corruption: $receiver exited ${CODE[$receiver]}, expected 1: $(cat "$out/logs/$receiver.log")"
  grep -qF "$expected" "$out/logs/$receiver.log" ||
    fail "$corruption: $receiver does not say \"$expected\": $(cat "$out/logs/$receiver.log")"
  for s in trajectory plant correction logger; do
    [ "$s" = "$receiver" ] && continue
    [ "${CODE[$s]}" -eq 1 ] || [ "${CODE[$s]}" -eq 2 ] || fail "$corruption: $s exited ${CODE[$s]}"
    grep -q "gyrocosim/${corruption%%:*}" "$out/logs/$s.log" ||
      fail "$corruption: $s does not name the topic: $(cat "$out/logs/$s.log")"
  done
  echo "$corruption: $receiver: $(grep -m 1 -F "$expected" "$out/logs/$receiver.log")"
  check_tables "$out" "$WORK/local" --status failed --min-rows 300

done

#!/usr/bin/env bash
# A participant speaks only for its own role (issue 19). The logger's valid identity (its
# certificate and signed permissions) publishes, once a secure co-simulation (paced at 30x)
# is under way, a Status claiming to be the plant: a copy of the plant's own (its instance,
# run id, scenario hash) with state FAILED, which without the identity check stops the run
# ("service plant ... failed"; the control run below, without security, shows it):
# 1. in the plant's identity partition gyrocosim.from.plant: Fast DDS refuses to create the
#    writer (the logger's grant does not allow that partition);
# 2. in the run's partition only: authenticated, permitted on the status topic, delivered to
#    every service; each ignores it with one warning naming the writer, the role it claims
#    and the partition it lacks, and the run completes bit for bit as gyro-sim's.
# Control: the same forged Status in a run without security stops it, every service naming
# the plant's "failure".
SECURE_PACE=30
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# forge LOG EXPECTED_CODE PROFILE RUN_ID ARGS...: gyro-intruder's forged plant FAILED.
forge() {
  local log="$1" expected="$2" profile="$3" run_id="$4" c=0
  shift 4
  start forger "$log" env FASTRTPS_DEFAULT_PROFILES_FILE="$profile" "$INTRUDER" --domain "$DOMAIN" \
    --run-id "$run_id" --status-malformed failed --role plant --spoof --duration 30 "$@"
  wait_for 60 forger
  sed 's/^/  forger: /' "$log" | grep -v 'SECURITY' || true
  [ "${CODE[forger]}" -eq "$expected" ] || fail "gyro-intruder $* exited with ${CODE[forger]}, expected $expected"
}

render "$WORK/logger-identity.xml" --security-dir "$CERTS" --identity logger
run_id="$(new_run_id)"
secure_start "$WORK/secure" "$run_id"
out="$SECURE_OUT"
forge "$WORK/forge-partition.log" 3 "$WORK/logger-identity.xml" "$run_id" --writer-partition gyrocosim.from.plant
# Fast DDS's own log lines share the file and may run on at a line's end (colour codes).
grep -qE '^writer=refused([^a-z_]|$)' "$WORK/forge-partition.log" || fail "the writer in gyrocosim.from.plant was not refused"
forge "$WORK/forge.log" 0 "$WORK/logger-identity.xml" "$run_id"
grep -qE '^sent failed: .* acknowledged=1([^0-9]|$)' "$WORK/forge.log" ||
  fail "the forged Status was not acknowledged by the run's status readers (not delivered)"
for n in "${COSIM_NAMES[@]}"; do exited "${PID[$n]}" && fail "$n ended before the forged Status was sent: not mid-run"; done
wait_for 240 "${COSIM_NAMES[@]}"
unchanged "$out"
for s in trajectory plant correction logger; do
  grep -q "warning: topic 'gyrocosim/status': ignoring the samples of writer .*: it claims role plant (instance 'gyro-plant@[^']*') but is not in partition 'gyrocosim.from.plant', which only that role's identity may publish in (its partitions: 'gyrocosim.run.[0-9a-f]*')" "$out/logs/$s.log" ||
    fail "$s did not warn of the writer speaking for the plant: $(grep -v SECURITY "$out/logs/$s.log" | tail -n 5)"
done
grep -h 'claims role plant' "$out/logs/correction.log" | sed 's/^/  /'
echo "the logger's identity claiming the plant's role: its writer in the plant's partition refused; its Status ignored by every service; the run unchanged"

# Control: the same Status without security stops the run.
run_id="$(new_run_id)"
cosim "$WORK/plain" "$run_id" GYROCOSIM_PROFILE=local
under_way "$WORK/plain" || fail "the plain run stopped before it was under way"
forge "$WORK/forge-plain.log" 0 "$REPO/deploy/profiles/local.xml" "$run_id"
wait_for 120 "${COSIM_NAMES[@]}"
for s in trajectory correction logger; do
  [ "${CODE[cosim-$s]}" -eq 2 ] || fail "control: $s exited with ${CODE[cosim-$s]}, expected 2 (stopped by the forged failure)"
  # The forged copy carries the step of the plant's Status it copied (-1 before the first).
  grep -Eq "service plant \(gyro-plant@[^)]*\) failed (after step [0-9]+|before completing any step): forged failure" \
    "$WORK/plain/logs/$s.log" ||
    fail "control: $s does not name the forged failure: $(tail -n 3 "$WORK/plain/logs/$s.log")"
done
echo "control: without security the same forged Status stopped the run (exit codes: trajectory ${CODE[cosim-trajectory]}, plant ${CODE[cosim-plant]}, correction ${CODE[cosim-correction]}, logger ${CODE[cosim-logger]})"

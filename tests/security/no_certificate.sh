#!/usr/bin/env bash
# An intruder without any security (the plain local profile: same transports, same domain)
# publishes torques with the run's id and steps throughout a secure co-simulation. First,
# the control: against a co-simulation WITHOUT security the same intruder reaches the
# plant (its writer matches the plant's and the logger's readers, and the run is spoiled).
# Then, against the secure co-simulation, it sees the services' participants announce
# themselves (the discovery announcements are plain by the DDS Security standard) but
# matches no endpoint and receives no sample, and no forged torque reaches the plant: the
# run completes with gyro-sim's files.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

run_id="$(new_run_id)"
control="$WORK/control"
intruder_start "$PROFILES/local.xml" "$run_id"
COSIM_ARGS=(--peer-timeout 5)  # the services that see the intruder stop; the others need not wait 30 s
cosim "$control" "$run_id" GYROCOSIM_PROFILE=local
COSIM_ARGS=()
wait_for 240 "${COSIM_NAMES[@]}"
intruder_stop
expect writer = created
expect writer_matched -ge 1
spoiled=0
for s in logger plant correction trajectory; do [ "${CODE[cosim-$s]}" -ne 0 ] && spoiled=1; done
if [ "$spoiled" = 0 ] && cmp -s "$WORK/reference/torques.csv" "$control/torques.csv"; then
  fail "control: the intruder matched the plant but the unsecured run was not affected"
fi
echo "control (no security): the intruder's torques reached the plant; the run was refused or spoiled"

run_id="$(new_run_id)"
secure="$WORK/secure"
intruder_start "$PROFILES/local.xml" "$run_id"
secure_cosim "$secure" "$run_id"
wait_for 240 "${COSIM_NAMES[@]}"
intruder_stop
expect participant = created
expect writer = created
expect writes -ge 100
expect participants -ge 1   # it was on the same domain and transport: it saw them announce
expect writer_matched -eq 0
expect reader_matched -eq 0
expect samples -eq 0
unchanged "$secure"
echo "secure: the intruder without a certificate matched nothing, received nothing, injected nothing"

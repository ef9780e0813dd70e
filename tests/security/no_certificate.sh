#!/usr/bin/env bash
# An intruder without any security (the plain local profile: same transports, same domain)
# publishes torques with the run's id and steps throughout a secure co-simulation. First,
# the control: against a co-simulation WITHOUT security the same intruder reaches the
# plant (its writer matches the plant's and the logger's readers, and its samples arrive:
# the run fails, or the plant reports the foreign torques it discarded, or the files differ).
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
# The services discard samples from a writer that is not their run's correction computer
# (services/dds), so the run may survive; but the samples got to the plant.
reached=""
for s in logger plant correction trajectory; do
  [ "${CODE[cosim-$s]}" -eq 0 ] || reached="the run failed ($s exited with ${CODE[cosim-$s]})"
done
if [ -z "$reached" ] && grep -q "gyrocosim/torques" "$control/logs/plant.log"; then
  reached="the plant received and reported them: $(grep -m1 "gyrocosim/torques" "$control/logs/plant.log")"
fi
if [ -z "$reached" ] && ! cmp -s "$WORK/reference/torques.csv" "$control/torques.csv"; then
  reached="the torques differ from gyro-sim's"
fi
[ -n "$reached" ] || fail "control: the intruder's writer matched, yet nothing shows its torques reached the plant"
echo "control (no security): the intruder's torques reached the plant: $reached"

run_id="$(new_run_id)"
intruder_start "$PROFILES/local.xml" "$run_id"
secure_start "$WORK/secure" "$run_id"
secure="$SECURE_OUT"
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

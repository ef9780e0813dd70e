#!/usr/bin/env bash
# A co-simulation under the secure profile (authentication, access control, encryption,
# the identities made by deploy/security/make-certs.sh) writes the same files as gyro-sim,
# bit for bit, and as the same co-simulation without security. The participants really
# run secured: each service's rendered profile names its own certificate, and the log
# shows no security error.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

plain="$WORK/plain"
cosim "$plain" "$(new_run_id)" GYROCOSIM_PROFILE=local
wait_for 240 "${COSIM_NAMES[@]}"
cosim_ok "$plain"

secure_start "$WORK/secure" "$(new_run_id)"
secure="$SECURE_OUT"
wait_for 240 "${COSIM_NAMES[@]}"
unchanged "$secure"
same_tables "$plain" "$secure"

for s in trajectory plant correction logger; do
  profile="$(ls "$GYROCOSIM_RUNTIME_DIR/$s-local-secure-"*.xml)"
  grep -q "<value>builtin.PKI-DH</value>" "$profile" || fail "$profile: no authentication plugin"
  grep -q "<value>file://$CERTS/$s/cert.pem</value>" "$profile" || fail "$profile: not the identity of $s"
  # One message is Fast DDS 2.9.1's own teardown race, not a security failure: a reader
  # being deleted (already unknown to the crypto plugin) still sends an ACKNACK, which
  # cannot be encrypted (seen once in CI, at the trajectory's end of run). Any other
  # security message fails.
  errors="$(grep "SECURITY" "$secure/logs/$s.log" | grep -v "Cannot find local reader.*encode_reader_submessage" || true)"
  [ -z "$errors" ] || fail "$s logged security errors: $errors"
done
echo "secure run identical to gyro-sim and to the run without security;" \
     "step time $(step_time "$plain") ms without, $(step_time "$secure") ms with security (wall_s / steps)"

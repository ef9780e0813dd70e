#!/usr/bin/env bash
# An intruder that impersonates the correction computer: a certificate with the very subject
# "CN=gyrocosim-correction", but from a CA of its own (made by the same make-certs.sh, so
# the CA even has the same name), with governance and permissions signed by that CA. Its
# participant starts (its own material is consistent) once a secure co-simulation (paced
# at 30x real time) is under way, publishes torques with the run's id and steps for the
# rest of it, and fails authentication with every service: no endpoint matched, no
# sample received, and the run equals gyro-sim.
SECURE_PACE=30
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

rogue="$WORK/rogue-certs"
make_certs "$rogue"
render "$WORK/intruder.xml" --security-dir "$rogue" --identity correction
grep -q "CN = gyrocosim-correction" <(openssl x509 -in "$rogue/correction/cert.pem" -noout -subject) ||
  fail "the forged certificate does not carry the correction computer's name"
! openssl verify -CAfile "$CERTS/ca/ca.cert.pem" "$rogue/correction/cert.pem" > /dev/null 2>&1 ||
  fail "the forged certificate verifies against the real CA"

run_id="$(new_run_id)"
secure_start "$WORK/secure" "$run_id"
out="$SECURE_OUT"
intruder_start "$WORK/intruder.xml" "$run_id"
wait_for 240 "${COSIM_NAMES[@]}"
intruder_stop
expect participant = created
expect writer = created
expect writes -ge 100
expect unauthorized -ge 1   # it tried the handshake and was turned down
expect authorized -eq 0
expect writer_matched -eq 0
expect reader_matched -eq 0
expect samples -eq 0
unchanged "$out"
echo "forged certificate: authentication failed with every service; nothing injected"

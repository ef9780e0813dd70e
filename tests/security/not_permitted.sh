#!/usr/bin/env bash
# Participants with a valid certificate of the deployment's CA but no permission to publish
# torques, started once a secure co-simulation (paced at 30x real time) is under way:
# 1. the logger's own identity and signed permissions (the logger may only subscribe):
#    it is authenticated by the services, but Fast DDS refuses to create its torques
#    writer (the local access-control check), so it cannot publish at all;
# 2. the logger's identity with permissions it granted itself (torques included), signed
#    by a CA of its own: its writer is created locally, but every service rejects the
#    forged permissions (logged as such), so it matches nothing and receives nothing.
# In both, the run equals gyro-sim bit for bit.
SECURE_PACE=30
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

render "$WORK/logger-identity.xml" --security-dir "$CERTS" --identity logger
run_id="$(new_run_id)"
secure_start "$WORK/logger-identity" "$run_id"
out="$SECURE_OUT"
intruder_start "$WORK/logger-identity.xml" "$run_id"
wait_for 240 "${COSIM_NAMES[@]}"
intruder_stop
expect participant = created
expect authorized -ge 1   # a genuine member of the domain
expect writer = refused
expect writes -eq 0
unchanged "$out"
grep -q "gyrocosim/torques topic not found in allow rule" "$WORK/intruder.out" ||
  fail "the refusal is not the access-control decision: $(cat "$WORK/intruder.out")"
echo "valid certificate, no permission: create_datawriter(gyrocosim/torques) refused"

# Self-granted permissions: the real logger grant plus the torques, signed by another CA.
rogue="$WORK/rogue-certs"
make_certs "$rogue"
sed 's|<publish><topics><topic>gyrocosim/status</topic></topics>|<publish><topics><topic>gyrocosim/status</topic><topic>gyrocosim/torques</topic></topics>|' \
  "$CERTS/permissions.xml" > "$WORK/self-granted.xml"
grep -A8 'CN=gyrocosim-logger' "$WORK/self-granted.xml" | grep -q '<publish><topics><topic>gyrocosim/status</topic><topic>gyrocosim/torques</topic></topics>' ||
  fail "could not write the self-granted permissions"
openssl smime -sign -text -in "$WORK/self-granted.xml" -out "$WORK/self-granted.p7s" \
  -signer "$rogue/ca/ca.cert.pem" -inkey "$rogue/ca/ca.key.pem" || fail "signing the self-granted permissions"
render "$WORK/self-granted-profile.xml" --security-dir "$CERTS" --identity logger \
  --permissions-ca "$rogue/ca/ca.cert.pem" --governance "$rogue/governance.p7s" --permissions "$WORK/self-granted.p7s"
run_id="$(new_run_id)"
secure_start "$WORK/self-granted" "$run_id"
out="$SECURE_OUT"
intruder_start "$WORK/self-granted-profile.xml" "$run_id"
wait_for 240 "${COSIM_NAMES[@]}"
intruder_stop
expect participant = created
expect writer = created
expect writes -ge 100
expect writer_matched -eq 0
expect reader_matched -eq 0
expect samples -eq 0
unchanged "$out"
grep -q "Error validating remote permissions" "$out/logs/plant.log" ||
  fail "the plant did not see (and reject) the self-granted permissions"
echo "valid certificate, self-granted permissions: rejected by the services; nothing injected"

#!/usr/bin/env bash
# The stability certificate of a distributed run: the logger computes it from each record's
# vehicle state and writes the same stability_certificate as gyro-sim, bit for bit, and
# shades the same intervals in its plots; on a polar leg that leaves section 4's region.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$REPO/tests/stability/scenarios/cert_polar.yaml"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" --plots > "$WORK/local.log" 2>&1 ||
  fail "gyro-sim failed: $(cat "$WORK/local.log")"
distributed "$scenario" "$WORK/dds" "logger plant correction trajectory"
same_tables "$WORK/local" "$WORK/dds"
local_cert="$(grep '^  "stability_certificate": ' "$WORK/local/summary.json")" || fail "gyro-sim's summary has no certificate"
dds_cert="$(grep '^  "stability_certificate": ' "$WORK/dds/summary.json")" || fail "the logger's summary has no certificate"
[ "$local_cert" = "$dds_cert" ] || fail "the certificates differ: gyro-sim $local_cert, logger $dds_cert"
python3 - "$WORK/dds/summary.json" <<'PY' || fail "the logger's certificate: $dds_cert"
import json, sys
c = json.load(open(sys.argv[1]))["stability_certificate"]
assert c["applies"] is True and c["holds_at_every_step"] is False and c["steps_outside"] > 0, c
assert c["first_outside_t_s"] is not None and c["min_margin"]["delta"] < 0, c
PY
cmp "$WORK/local/plots.gp" "$WORK/dds/plots.gp" || fail "the logger's plots.gp differs from gyro-sim's"
grep -q '^set object rect' "$WORK/dds/plots.gp" || fail "the logger's plots shade no interval"
[ -s "$WORK/dds/angles.png" ] || fail "the logger wrote no angles.png"
echo "logger and gyro-sim: the same certificate, bit for bit: $dds_cert"

#!/usr/bin/env bash
# Manoeuvres and a recorded NMEA track through the four services: the distributed run writes
# gyro-sim's four tables bit for bit (a turning, accelerating ship; deploy/scenarios/tracks/
# voyage.nmea played (gyro-sim plays it whole with duration: auto), its skipped sentences counted in summary.json).
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"

# Shortened to keep CI short: the turn and the change of speed; 400 s of the track.
sed 's/duration: 1200,/duration: 700,/' "$REPO/deploy/scenarios/ship-manoeuvres.yaml" > "$WORK/ship-manoeuvres.yaml"
sed "s|nmea: tracks/|nmea: $REPO/deploy/scenarios/tracks/|; s/duration: auto,/duration: 400,/" \
  "$REPO/deploy/scenarios/nmea-voyage.yaml" > "$WORK/nmea-voyage.yaml"
for name in ship-manoeuvres nmea-voyage; do
  scenario="$WORK/$name.yaml"
  "$BIN/gyro-sim" "$scenario" --out "$WORK/$name-local" > "$WORK/$name-local.log" 2>&1 ||
    fail "gyro-sim failed on $name: $(cat "$WORK/$name-local.log")"
  distributed "$scenario" "$WORK/$name-dds" "logger plant correction trajectory"
  same_tables "$WORK/$name-local" "$WORK/$name-dds"
  echo "$name: $(rows "$WORK/$name-dds") rows identical to gyro-sim"
done
/usr/bin/python3 - "$WORK/nmea-voyage-dds/summary.json" <<'PY' || fail "nmea-voyage: summary.json"
import json, sys
v = json.load(open(sys.argv[1]))["configuration"]["vehicle"]
assert v["fixes"] == 1197 and v["skipped"] == {"invalid": 2, "void_fix": 3, "out_of_order": 0, "other": 124}, v
assert v["speed_log_readings"] == 1196 and v["track_duration"] == 1197, v
PY

#!/usr/bin/env bash
# The distributed run writes the same four tables as the single-process gyro-sim, bit for
# bit, for a two-rotor flight with instrument errors and a single-rotor voyage (dt 0.2 s).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

for name in flight_short single_rotor_short; do
  scenario="$SCENARIOS/$name.yaml"
  "$BIN/gyro-sim" "$scenario" --out "$WORK/$name-local" > "$WORK/$name-local.log" 2>&1 ||
    fail "gyro-sim failed on $name: $(cat "$WORK/$name-local.log")"
  distributed "$scenario" "$WORK/$name-dds" "logger plant correction trajectory"
  same_tables "$WORK/$name-local" "$WORK/$name-dds"
  n=$(rows "$WORK/$name-dds")
  steps=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$WORK/$name-dds/summary.json")
  [ "$n" -eq $((steps + 1)) ] || fail "$name: $n rows for $steps steps"
  python3 - "$WORK/$name-dds/summary.json" "$steps" <<'PY' || fail "$name: summary.json"
import json, sys
s = json.load(open(sys.argv[1]))
n = int(sys.argv[2]) + 1
assert s["mode"] == "distributed" and s["status"] == "completed", s
assert s["samples_per_topic"] == {"records": n}, s
PY
  echo "$name: $n rows identical to gyro-sim"
done

#!/usr/bin/env bash
# The replacement contract is enough: gyro-standalone-correction (written only from the
# README's contract, with none of gyrocosim's libraries) takes the place of gyro-correction
# and the run's four tables equal gyro-sim's, bit for bit, also while malformed Status
# samples arrive. Then the same for a plugin law and for a trajectory replayed from a
# recorded vehicle.csv, in the distributed run.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scenario="$SCENARIOS/flight_short.yaml"

"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"

# start_standalone_run OUT SCENARIO: logger, plant and trajectory through their launch scripts,
# the standalone correction computer in place of gyro-correction; sets out and run_id.
start_standalone_run() {
  out="$1"
  local sc="$2"
  mkdir -p "$out/logs"
  run_id="$(new_run_id)"
  PID=()
  start logger "$out/logs/logger.log" "$sc" --domain "$DOMAIN" --run-id "$run_id" --out "$out"
  start plant "$out/logs/plant.log" "$sc" --domain "$DOMAIN" --run-id "$run_id"
  FASTRTPS_DEFAULT_PROFILES_FILE="$REPO/deploy/profiles/local.xml" \
    "$BIN/gyro-standalone-correction" "$sc" --domain "$DOMAIN" --run-id "$run_id" > "$out/logs/correction.log" 2>&1 &
  PID[correction]=$!
  ALL_PIDS+=($!)
  shm_track "$SHM_TRACK" "$!"
  start trajectory "$out/logs/trajectory.log" "$sc" --domain "$DOMAIN" --run-id "$run_id"
}

# 1. The standalone correction computer in place of gyro-correction.
start_standalone_run "$WORK/standalone" "$scenario"
wait_all 120
for s in "${!CODE[@]}"; do
  [ "${CODE[$s]}" -eq 0 ] || { tail -n 20 "$out"/logs/*.log >&2; fail "$s exited with ${CODE[$s]}"; }
done
same_tables "$WORK/local" "$out"
echo "standalone correction computer: tables identical to gyro-sim"

# 2. Nothing from the wire is trusted, by the standalone computer either: malformed Status
# samples in the run's partition (gyro-intruder, each kind from a writer of its own) are
# ignored with one warning each naming the topic and the value, strings escaped; the run
# still equals gyro-sim's.
INTRUDER="$BIN/../tests/gyro-intruder"
[ -x "$INTRUDER" ] || fail "$INTRUDER not built"
paced="$WORK/paced.yaml"
edit_scenario "$scenario" "$paced" "pace: fast=>pace: 8"
start_standalone_run "$WORK/standalone-malformed" "$paced"
wait_rows "$out/truth.csv" 100 60
code=0
FASTRTPS_DEFAULT_PROFILES_FILE="$REPO/deploy/profiles/local.xml" "$INTRUDER" --domain "$DOMAIN" --run-id "$run_id" \
  --duration 30 --status-malformed role,state,step-negative,step-huge,instance-empty,instance-control \
  > "$WORK/intruder.log" 2>&1 || code=$?
[ "$code" -eq 0 ] || fail "gyro-intruder exited with $code: $(cat "$WORK/intruder.log")"
exited "${PID[logger]}" && fail "the run ended before every malformed sample was sent (slow machine?)"
wait_all 120
for s in "${!CODE[@]}"; do
  [ "${CODE[$s]}" -eq 0 ] || { tail -n 20 "$out"/logs/*.log >&2; fail "$s exited with ${CODE[$s]}"; }
done
log="$out/logs/correction.log"
bad="$(LC_ALL=C grep -naP '[\x00-\x08\x0b-\x1f\x7f]' "$log" | cat -v)" || true
[ -z "$bad" ] || fail "the standalone computer's log holds raw control characters: $bad"
for expect in "role 7 is not" "state 42 is not" "step -5 is outside" "step 1000000000000 is outside" \
              "of 0 characters (1 to 63 allowed)" "outside printable ASCII"; do
  n="$(grep "warning: gyrocosim/status: ignoring the statuses of writer" "$log" | grep -cF -- "$expect")" || true
  [ "$n" -eq 1 ] || fail "the standalone computer warned $n time(s) of '$expect', expected once: $(cat -v "$log")"
done
same_tables "$WORK/local" "$out"
echo "standalone correction computer: malformed statuses ignored with one warning each; tables identical"

# 3. The example plugin law, distributed, equals the built-in law's gyro-sim run.
sed "s|law: roitenberg1965|law: plugin, path: $BIN/../lib/libgyrocosim_example_law.so|" "$scenario" > "$WORK/plugin.yaml"
grep -q "law: plugin" "$WORK/plugin.yaml" || fail "could not make the plugin scenario"
distributed "$WORK/plugin.yaml" "$WORK/plugin" "plant logger trajectory correction"
same_tables "$WORK/local" "$WORK/plugin"
echo "plugin law (distributed): tables identical to roitenberg1965 in gyro-sim"

# 4. Replay of the recorded vehicle.csv, distributed.
python3 - "$scenario" "$WORK/local/vehicle.csv" > "$WORK/replay.yaml" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
# Replace the vehicle section (start + legs) by a replay of the recording; keep instruments.
m = re.search(r"^vehicle:.*?(?=^\S)", text, re.S | re.M)
assert m, "no vehicle section"
ins = re.search(r"instruments:\s*(\{[^}]*\})", m.group(0))
body = "vehicle: {replay: %s%s}\n" % (sys.argv[2], ", instruments: " + ins.group(1) if ins else "")
sys.stdout.write(text[:m.start()] + body + text[m.end():])
PY
distributed "$WORK/replay.yaml" "$WORK/replay" "correction trajectory logger plant"
same_tables "$WORK/local" "$WORK/replay"
echo "replayed trajectory (distributed): tables identical to the recorded run"

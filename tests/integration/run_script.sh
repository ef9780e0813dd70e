#!/usr/bin/env bash
# deploy/run.sh end to end (with the programs of this build, GYROCOSIM_BIN_DIR): from
# another working directory it runs a scenario, prints the summary and writes the same
# tables as gyro-sim; when the plant fails it exits non-zero naming the plant; on SIGTERM
# it stops everything and exits 130. Never a process or a shared-memory file left.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/flight_short.yaml"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > /dev/null
(cd / && "$REPO/deploy/run.sh" "$scenario" --out "$WORK/ok" --domain "$DOMAIN") > "$WORK/ok.out" 2>&1 ||
  fail "run.sh failed: $(cat "$WORK/ok.out")"
cat "$WORK/ok.out"
cat "$WORK/ok/logs/shm-files" >> "$SHM_TRACK"
grep -q "flight-short: completed, 1800 steps, 180.0 s simulated" "$WORK/ok.out" || fail "no summary printed"
same_tables "$WORK/local" "$WORK/ok"
[ -z "$(on_domain)" ] || fail "processes left after run.sh: $(on_domain)"

code=0
"$REPO/deploy/run.sh" "$SCENARIOS/plant_singular.yaml" --out "$WORK/singular" --domain "$DOMAIN" \
  > "$WORK/singular.out" 2>&1 || code=$?
cat "$WORK/singular.out"
cat "$WORK/singular/logs/shm-files" >> "$SHM_TRACK"
[ "$code" -ne 0 ] || fail "run.sh exited 0 although the plant failed"
grep -q "run.sh: the run failed: plant " "$WORK/singular.out" || fail "run.sh does not name the plant"
grep -q "gyrosphere singular" "$WORK/singular.out" || fail "run.sh does not show the plant's error"
python3 - "$WORK/singular/summary.json" <<'PY' || fail "summary.json of the failed run"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "failed" and "plant" in s["error"], s
PY
[ -z "$(on_domain)" ] || fail "processes left after the failed run: $(on_domain)"

sed 's/pace: fast/pace: 10/' "$scenario" > "$WORK/slow.yaml"
"$REPO/deploy/run.sh" "$WORK/slow.yaml" --out "$WORK/stopped" --domain "$DOMAIN" > "$WORK/stopped.out" 2>&1 &
runner=$!
ALL_PIDS+=("$runner")
for t in $(seq 100); do grep -q '^t = ' "$WORK/stopped/logs/logger.log" 2>/dev/null && break; sleep 0.1; done
sleep 1
kill -TERM "$runner"
code=0
wait "$runner" || code=$?
cat "$WORK/stopped.out"
cat "$WORK/stopped/logs/shm-files" >> "$SHM_TRACK"
[ "$code" -eq 130 ] || fail "run.sh exited $code after SIGTERM, expected 130"
python3 - "$WORK/stopped/summary.json" <<'PY' || fail "summary.json of the interrupted run"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "interrupted" and s["last_step"] > 0, s
PY
[ -z "$(on_domain)" ] || fail "processes left after SIGTERM: $(on_domain)"

#!/usr/bin/env bash
# SIGINT and SIGTERM to deploy/run.sh in the middle of a run: it stops every service,
# exits 130, leaves no process or /dev/shm file; summary.json says "interrupted" and
# every sample the logger received is on disk (valid rows, a prefix of gyro-sim's).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: 20"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
for sig in INT TERM; do
  out="$WORK/$sig"
  # A background job of a script has SIGINT ignored, and bash cannot trap a signal it
  # inherited ignored: restore the default as an interactive shell's job would have it.
  env --default-signal=INT "$REPO/deploy/run.sh" "$scenario" --out "$out" --domain "$DOMAIN" > "$WORK/$sig.out" 2>&1 &
  runner=$!
  ALL_PIDS+=("$runner")
  wait_rows "$out/truth.csv" 300 60
  kill -"$sig" "$runner"
  code=0
  wait "$runner" || code=$?
  cat "$WORK/$sig.out"
  [ -f "$out/logs/shm-files" ] && cat "$out/logs/shm-files" >> "$SHM_TRACK"
  [ "$code" -eq 130 ] || fail "run.sh exited $code after SIG$sig, expected 130"
  grep -q "run.sh: interrupted: stopping the services" "$WORK/$sig.out" || fail "run.sh does not say it was interrupted"
  [ -z "$(on_domain)" ] || fail "processes left after SIG$sig: $(on_domain)"
  check_tables "$out" "$WORK/local" --status interrupted --min-rows 300
  echo "SIG$sig: run.sh stopped everything and exited 130; summary.json: interrupted"
done

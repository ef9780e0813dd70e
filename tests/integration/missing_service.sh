#!/usr/bin/env bash
# Start-up: with one service missing, the three others give up after the peer timeout
# (--peer-timeout 3) with an error that names the missing service. The first to give up
# exits 1 and tells the others, which stop too (exit 2, quoting its message) if their
# own timeout has not yet expired. The logger's summary.json says the run failed, and why.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/flight_short.yaml"
for missing in trajectory plant correction logger; do
  run_id="$(new_run_id)"
  out="$WORK/without-$missing"
  mkdir -p "$out"
  PID=()
  begin=$(date +%s%N)
  for s in trajectory plant correction logger; do
    [ "$s" = "$missing" ] && continue
    extra=()
    [ "$s" = logger ] && extra=(--out "$out")
    start "$s" "$out/$s.log" "$scenario" --domain "$DOMAIN" --run-id "$run_id" --peer-timeout 3 "${extra[@]}"
  done
  wait_all 30
  elapsed_ms=$((($(date +%s%N) - begin) / 1000000))
  own=0
  for s in "${!CODE[@]}"; do
    case "${CODE[$s]}" in
      1) own=$((own + 1)) ;;
      2) ;;
      *) fail "without $missing: $s exited with ${CODE[$s]}, expected 1 or 2: $(cat "$out/$s.log")" ;;
    esac
    grep -q "missing service(s): $missing (never seen" "$out/$s.log" ||
      fail "without $missing: $s does not name the missing service: $(cat "$out/$s.log")"
  done
  [ "$own" -ge 1 ] || fail "without $missing: no service reported the time-out itself"
  if [ "$missing" != logger ]; then
    # The run directory says how the run ended, even when it never started.
    python3 - "$out/summary.json" "$missing" <<'PY' || fail "without $missing: summary.json: $(cat "$out/summary.json" 2>&1)"
import json, sys
s = json.load(open(sys.argv[1]))
assert s["status"] == "failed" and sys.argv[2] in s["error"], s
assert s["samples_per_topic"]["records"] == 0, s
PY
  fi
  [ "$elapsed_ms" -ge 3000 ] && [ "$elapsed_ms" -le 10000 ] ||
    fail "without $missing: the services gave up after $elapsed_ms ms, expected 3 s (+ start-up)"
  echo "without $missing: all three named it and stopped after $elapsed_ms ms"
done
echo "example:"; cat "$WORK"/without-logger/*.log

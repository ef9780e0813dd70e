#!/usr/bin/env bash
# How often a secure start-up stalls, and how often a user still sees it (issue 19):
# STARTUPS (default 2, what CI runs; 50 or more on demand) secure co-simulations started
# one after the other, the four services at once through their launch scripts (default
# peer timeout), each compared with gyro-sim. A start-up whose first attempt stalled in
# Fast DDS 2.9.1's secure discovery is started again by the launch scripts
# (startup_retry.sh): counted as a first-attempt failure, the rate before the retry; one
# that still fails counts against the retry, the rate after it. Prints both and writes them
# to WORK/startup-loop.json; fails if any start-up failed after its retry.
#   STARTUPS=50 tests/security/startup_loop.sh build/bin 193 /tmp/startup-loop
# The rate before: GYROCOSIM_STARTUP_RETRY=0 (no retry; then every stall is a failure), and
# GOVERNANCE="--rtps-protection SIGN --metadata-protection ENCRYPT" for the governance of
# before session 8 (make-certs.sh options).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
if [ -n "${GOVERNANCE:-}" ]; then
  # shellcheck disable=SC2086 # the options are words
  "$REPO/deploy/security/make-certs.sh" "$CERTS" --force $GOVERNANCE > "$CERTS.log" 2>&1 ||
    fail "make-certs.sh $GOVERNANCE failed: $(cat "$CERTS.log")"
fi

n="${STARTUPS:-2}"
[[ "$n" =~ ^[0-9]+$ ]] && [ "$n" -ge 1 ] || fail "STARTUPS=$n: expected a positive integer"
stalled=0 failed=0 begin=$(date +%s)
for i in $(seq 1 "$n"); do
  out="$WORK/run-$i"
  secure_cosim "$out" "$(new_run_id)"
  wait_for 300 "${COSIM_NAMES[@]}"
  ok=1
  for s in logger plant correction trajectory; do [ "${CODE[cosim-$s]}" -eq 0 ] || ok=0; done
  [ "$ok" = 1 ] && { same_tables "$WORK/reference" "$out" || ok=0; }
  note=0
  grep -q 'NOTE: the secure start-up stalled' "$out"/logs/*.log && note=1
  stalled=$((stalled + note))
  [ "$ok" = 1 ] || failed=$((failed + 1))
  echo "start-up $i: $([ "$note" = 1 ] && echo "stalled, started again: " || echo "first attempt: ")$([ "$ok" = 1 ] && echo completed || echo FAILED)"
  [ "$ok" = 1 ] && rm -rf "$out"
done
load="$(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$WORK/startup-loop.json" "$n" "$stalled" "$failed" "$(($(date +%s) - begin))" "$load" <<'PY'
import json, os, sys
path, n, stalled, failed, seconds, load = sys.argv[1], *map(int, sys.argv[2:6]), sys.argv[6]
result = {"retry": os.environ.get("GYROCOSIM_STARTUP_RETRY", "1") != "0", "governance": os.environ.get("GOVERNANCE", "default"),
          "startups": n, "first_attempt_failures": stalled, "failures_after_retry": failed,
          "first_attempt_failure_rate": stalled / n, "failure_rate_after_retry": failed / n,
          "seconds": seconds, "loadavg_at_end": load}
json.dump(result, open(path, "w"), indent=2)
print(json.dumps(result))
PY
[ "$failed" -eq 0 ] || fail "$failed of $n secure start-ups failed after their retry (logs in $WORK/run-*)"

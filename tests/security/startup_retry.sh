#!/usr/bin/env bash
# The launch scripts recover from a stalled secure start-up by themselves (issue 19): with
# a secure profile, a loop member that stops in start-up the way Fast DDS 2.9.1's secure
# discovery now and then stalls (deploy/security/startup-failure.ere) is started once more,
# and says so. The stall is made here by starting the trajectory late: the other three
# (peer timeout 15 s) fail their first start-up naming it as never seen, start again 4 s
# later, and meet the trajectory, started 6 s after their first failure (peer timeout 30 s);
# the run completes and equals gyro-sim's. Meanwhile, in another run on the domain, a logger alone (peer timeout
# 6 s) retries once only and exits with its start-up failure, having said twice that the
# others were missing.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

note="NOTE: the secure start-up stalled"
# start_services OUT RUN_ID PEER_TIMEOUT SERVICE...: secure, through the launch scripts.
start_services() {
  local out="$1" run_id="$2" timeout="$3" s extra
  shift 3
  mkdir -p "$out/logs"
  for s in "$@"; do
    extra=()
    [ "$s" = logger ] && extra=(--out "$out")
    start "cosim-$s" "$out/logs/$s.log" env GYROCOSIM_PROFILE=secure GYROCOSIM_SECURITY_DIR="$CERTS" \
      "$LAUNCH/$s.sh" "$SCENARIO" --domain "$DOMAIN" --run-id "$run_id" --peer-timeout "$timeout" "${extra[@]}"
  done
}
# noted OUT N SERVICE...: each said N times that it starts again.
noted() {
  local out="$1" count="$2" s n
  shift 2
  for s in "$@"; do
    n="$(grep -c "launch/$s.sh: $note" "$out/logs/$s.log")" || true
    [ "$n" -eq "$count" ] || fail "$s said $n time(s) that it starts again, expected $count: $(grep -v SECURITY "$out/logs/$s.log" | tail -n 5)"
  done
}

alone="$WORK/alone"
mkdir -p "$alone/logs"
start alone "$alone/logs/logger.log" env GYROCOSIM_PROFILE=secure GYROCOSIM_SECURITY_DIR="$CERTS" \
  "$LAUNCH/logger.sh" "$SCENARIO" --domain "$DOMAIN" --run-id "$(new_run_id)" --peer-timeout 6 --out "$alone"
out="$WORK/late"
run_id="$(new_run_id)"
start_services "$out" "$run_id" 15 logger plant correction
for t in $(seq 400); do
  [ "$(cat "$out"/logs/*.log | grep -c "$note")" -ge 3 ] && break
  sleep 0.1
done
noted "$out" 1 logger plant correction
# After their 4 s pause, once their second instances are up (a participant that joins while
# the first instances leave was once never discovered by the second ones, for 30 s).
sleep 6
start_services "$out" "$run_id" 30 trajectory
wait_for 120 "${COSIM_NAMES[@]}"
unchanged "$out"
noted "$out" 1 logger plant correction
grep -h "$note" "$out/logs/plant.log" | sed 's/^/  /'
echo "a stalled secure start-up: each service started once more by itself; the run completed unchanged"

wait_for 60 alone
[ "${CODE[alone]}" -eq 1 ] || fail "the logger alone exited with ${CODE[alone]}, expected 1 (its start-up failure)"
noted "$alone" 1 logger
[ "$(grep -c 'missing service(s): trajectory, plant, correction' "$alone/logs/logger.log")" -eq 2 ] ||
  fail "the logger alone did not name the missing services at both start-ups: $(grep -v SECURITY "$alone/logs/logger.log")"
echo "a logger alone: one retry only, then its start-up failure (exit 1)"

#!/usr/bin/env bash
# faults.sh BIN DOMAIN WORK SERVICE SIGNAL: a service killed (KILL), hung (STOP) or dying of
# a fault (SEGV: its log must hold its crash report, services/dds crash_report.hpp) in the
# middle of a deploy/run.sh run (paced at 20 x real time, the default cosim.liveliness_timeout 5 s).
# Checks: every other service reports the loss within the lease (+ margin), naming the
# lost service and the steps completed, and exits 2; run.sh exits non-zero naming it and
# stops everything (also the stopped one); the logger's tables are valid, a prefix of
# gyro-sim's, and hold every sample the logger received (or, when the logger itself was
# killed, at least every step it had reported recorded); no process or /dev/shm file of
# the run is left. Prints the detection time of each remaining service.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
[ $# -eq 2 ] || fail "usage: faults.sh BIN DOMAIN WORK SERVICE KILL|STOP|SEGV"
victim="$1"
signal="$2"
# The default lease, not a shorter one for speed: a process killed while it holds the lock
# of its shared-memory port stalls every sender to that port for 1 s in Fast DDS 2.9.1
# (its interprocess mutexes time out: "owner died without unlocking?"), and with a 2 s
# lease that stall made a healthy plant look lost in CI. GYROCOSIM_FAULT_LEASE_S=N tries
# another lease (the run lasts 9 s: at most 6).
lease_s="${GYROCOSIM_FAULT_LEASE_S:-5}"
[[ "$lease_s" =~ ^[1-6]$ ]] || fail "GYROCOSIM_FAULT_LEASE_S=$lease_s: expected a whole number of seconds in [1, 6]"
# The lease runs from the last assertion (every lease / 4) to its expiry; allow 1.5 s on
# top for a loaded machine. A detection through the participant lease (10 s) or a
# blocked write (5 s) would fail this bound.
bound_ms=$((lease_s * 1000 + 1500))

scenario="$WORK/fault.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" \
  "pace: fast, peer_timeout: 20=>pace: 20, peer_timeout: 20, liveliness_timeout: $lease_s"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"

out="$WORK/run"
[ "$signal" != SEGV ] || ulimit -c 0   # the crash report is the test, not a core file in the build tree
"$REPO/deploy/run.sh" "$scenario" --out "$out" --domain "$DOMAIN" > "$WORK/run.out" 2>&1 &
runner=$!
ALL_PIDS+=("$runner")
# 2 s into the run (it lasts 9 s).
wait_rows "$out/truth.csv" 400 60
pid="$(pid_of "$victim")"
[ -n "$pid" ] || fail "no gyro-$victim process on domain $DOMAIN"
others=()
for s in trajectory plant correction logger; do [ "$s" = "$victim" ] || others+=("$s"); done

begin=$(date +%s%N)
kill -"$signal" "$pid"
declare -A detected=()
while :; do
  now=$(date +%s%N)
  for s in "${others[@]}"; do
    if [ -z "${detected[$s]:-}" ] && grep -q "stopped: lost service $victim (" "$out/logs/$s.log" 2>/dev/null; then
      detected[$s]=$(((now - begin) / 1000000))
    fi
  done
  [ ${#detected[@]} -eq ${#others[@]} ] && break
  [ $(((now - begin) / 1000000)) -lt 15000 ] || break
  sleep 0.02
done
code=0
wait "$runner" || code=$?
cat "$WORK/run.out"
[ -f "$out/logs/shm-files" ] && cat "$out/logs/shm-files" >> "$SHM_TRACK"

report="detection of $victim (SIG$signal), lease $lease_s s:"
for s in "${others[@]}"; do
  [ -n "${detected[$s]:-}" ] || { tail -n 5 "$out"/logs/*.log >&2; fail "$s never reported the loss of $victim"; }
  report="$report $s $(awk -v ms="${detected[$s]}" 'BEGIN { printf "%.2f s", ms / 1000 }')"
  [ "${detected[$s]}" -le "$bound_ms" ] || fail "$s took ${detected[$s]} ms to detect the loss (bound $bound_ms ms)"
  line="$(tr '\r' '\n' < "$out/logs/$s.log" | grep -m 1 "stopped: lost service $victim (")"
  echo "  $s: $line"
  [[ "$line" == *"no sign of life for $lease_s s"* ]] || fail "$s does not say why: $line"
  [[ "$line" == *"(this service completed every step up to "[0-9]*")" ]] || fail "$s does not give its last step: $line"
  [[ "$line" == *"the logger has recorded every step up to "[0-9]* ]] || fail "$s does not give the run's last recorded step: $line"
done
echo "$report"

[ "$code" -ne 0 ] || fail "run.sh exited 0 although $victim was lost"
grep -q "run.sh: the run failed: .*$victim" "$WORK/run.out" || fail "run.sh does not name $victim as the cause"
grep -q "run.sh: stopped because of it:" "$WORK/run.out" || fail "run.sh does not list the services that stopped"
exited "$pid" || fail "gyro-$victim (pid $pid) still exists after run.sh returned"
[ -z "$(on_domain)" ] || fail "processes left after run.sh: $(on_domain)"

if [ "$signal" = SEGV ]; then
  log="$out/logs/$victim.log"
  grep -q "^gyro-$victim: fatal signal SEGV (Segmentation fault); the call stack" "$log" ||
    fail "gyro-$victim's log has no crash report: $(tail -n 5 "$log")"
  frames=$(sed -n "/^gyro-$victim: fatal signal SEGV/,/^gyro-$victim: end of the call stack/p" "$log" | grep -c '^/.*\[0x[0-9a-f]*\]$' || true)
  [ "$frames" -ge 3 ] || fail "gyro-$victim's crash report lists $frames frames of its call stack (expected 3 or more)"
  grep -q "^gyro-$victim: end of the call stack" "$log" || fail "gyro-$victim's crash report does not end"
  grep -q "^    gyro-$victim: fatal signal SEGV" "$WORK/run.out" || fail "run.sh does not show gyro-$victim's crash report"
  echo "gyro-$victim's crash report: $frames frames"
fi

if [ "$victim" = logger ]; then
  # Killed: no summary. Every step the logger had reported recorded must be on disk.
  recorded=$(cat "$out"/logs/*.log | tr '\r' '\n' | sed -n 's/.*the logger has recorded every step up to \([0-9]*\).*/\1/p' |
             sort -n | tail -n 1)
  check_tables "$out" "$WORK/local" --min-rows $((recorded + 1))
  echo "the logger reported steps 0..$recorded recorded before it died; all are on disk"
else
  check_tables "$out" "$WORK/local" --status failed
fi

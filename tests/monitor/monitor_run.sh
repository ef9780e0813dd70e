#!/usr/bin/env bash
# gyro-monitor on real runs. monitor_run.sh BIN DOMAIN WORK MODE, MODE one of
#   browser_live      a run with the monitor, Debian's chromium headless on its page
#                     (tests/monitor/browser.js): the four members, the step counter moving,
#                     the plots drawn, the certificate badge, "completed" at the end
#   browser_recorded  gyro-monitor --run DIR on gyro-sim's run directory, the same page
#   safety            bad HTTP while a page is open (http_abuse.py): error statuses, no crash,
#                     no stall; SIGTERM then exits 143
#   kill              the monitor, a page open, SIGKILLed mid-run
# Every live mode: the run completes and its files equal gyro-sim's bit for bit.
# Screenshots (browser modes) are left in WORK as artefacts.
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
mode="${1:?usage: monitor_run.sh BIN DOMAIN WORK browser_live|browser_recorded|safety|kill}"
HERE="$REPO/tests/monitor"
NODE_MODULES="$REPO/deploy/monitor/node_modules"

# 1800 steps: at 15 x real time 12 s, time for the page to see every member (each
# re-announces every 1.25 s) and the steps move; at 10 x 18 s for the HTTP cases (about 8 s
# of them, after the first 100 steps, under a load of 14 on the 2 cores); 20 x otherwise.
pace=20
[ "$mode" = safety ] && pace=10
[ "$mode" = browser_live ] && pace="${MONITOR_PACE:-15}"  # the README's screenshot: MONITOR_PACE=8 README_SHOT_STEP=1000
scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: $pace"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
run_id=$((RANDOM * 32768 + RANDOM + 1))
out="$WORK/run"

# start_monitor ARGS...: gyro-monitor on a free port; sets MON (pid) and URL.
start_monitor() {
  "$LAUNCH/monitor.sh" --listen 127.0.0.1:0 "$@" > "$WORK/monitor.out" 2> "$WORK/monitor.err" &
  MON=$!
  ALL_PIDS+=($!)
  shm_track "$SHM_TRACK" "$!"
  local t
  for t in $(seq 200); do
    URL="$(sed -n 's|^gyro-monitor: \(http://127.0.0.1:[0-9]*/\).*|\1|p' "$WORK/monitor.out")"
    [ -n "$URL" ] && return 0
    exited "$MON" && fail "gyro-monitor exited: $(cat "$WORK/monitor.err")"
    sleep 0.05
  done
  fail "gyro-monitor printed no address within 10 s"
}
need_browser() {
  [ -x /usr/bin/chromium ] || fail "/usr/bin/chromium is missing: run deploy/setup.sh"
  [ -d "$NODE_MODULES/puppeteer-core" ] || fail "$NODE_MODULES/puppeteer-core is missing: run deploy/setup.sh (npm ci)"
}
run_ends() {
  wait_all 120
  local s
  for s in trajectory plant correction logger; do
    [ "${CODE[$s]}" -eq 0 ] || { tail -n 20 "$out"/logs/*.log >&2; fail "$s exited with ${CODE[$s]}"; }
  done
  same_tables "$out" "$WORK/local"
  echo "the run completed; its files equal gyro-sim's"
}
# stop_monitor EXPECTED_CODE: SIGTERM, then the exit code.
stop_monitor() {
  kill -TERM "$MON"
  local t code=0
  for t in $(seq 150); do exited "$MON" && break; sleep 0.1; done
  exited "$MON" || fail "gyro-monitor still running 15 s after SIGTERM"
  wait "$MON" || code=$?
  [ "$code" -eq "$1" ] || fail "gyro-monitor exited $code, expected $1: $(cat "$WORK/monitor.err")"
  if grep -q "warning" "$WORK/monitor.err"; then fail "gyro-monitor warned: $(cat "$WORK/monitor.err")"; fi
}

case "$mode" in
  browser_live)
    need_browser
    start_monitor --domain "$DOMAIN" --run-id "$run_id" --scenario "$scenario"
    PAGE_OPEN_FILE="$WORK/page-open" node "$HERE/browser.js" live "$URL" "$WORK/completed.png" "$WORK/running.png" \
      > "$WORK/browser.json" 2> "$WORK/browser.err" &
    browser=$!
    ALL_PIDS+=($!)
    for t in $(seq 600); do [ -f "$WORK/page-open" ] || exited "$browser" || { sleep 0.1; continue; }; break; done
    [ -f "$WORK/page-open" ] || fail "the browser did not open the page within 60 s: $(cat "$WORK/browser.err")"
    start_run "$out" "$scenario" "$run_id"
    wait "$browser" || fail "the browser test failed: $(cat "$WORK/browser.err"); screenshots in $WORK"
    cat "$WORK/browser.json"
    run_ends
    stop_monitor 143
    ;;
  browser_recorded)
    need_browser
    start_monitor --run "$WORK/local"
    node "$HERE/browser.js" recorded "$URL" "$WORK/recorded.png" | tee "$WORK/browser.json" ||
      fail "the browser test failed (above); screenshot in $WORK"
    stop_monitor 143
    ;;
  safety)
    start_monitor --domain "$DOMAIN" --run-id "$run_id"
    port="$(sed 's|.*:\([0-9]*\)/$|\1|' <<< "$URL")"
    # A second monitor on the same port is refused (it must not share the connections).
    code=0
    "$LAUNCH/monitor.sh" --run "$WORK/local" --listen "127.0.0.1:$port" > "$WORK/second.out" 2>&1 || code=$?
    [ "$code" -eq 1 ] && grep -q "cannot listen on 127.0.0.1:$port" "$WORK/second.out" ||
      fail "a second monitor on port $port: exit $code: $(cat "$WORK/second.out")"
    start_run "$out" "$scenario" "$run_id"
    wait_rows "$out/truth.csv" 100 60
    python3 "$HERE/http_abuse.py" "$port" || fail "bad HTTP was not answered as it should (above)"
    exited "$MON" && fail "gyro-monitor died: $(cat "$WORK/monitor.err")"
    exited "${PID[logger]}" && fail "the run ended before the HTTP cases did: not mid-run"
    run_ends
    stop_monitor 143
    ;;
  kill)
    start_monitor --domain "$DOMAIN" --run-id "$run_id" --scenario "$scenario"
    start_run "$out" "$scenario" "$run_id"
    wait_rows "$out/truth.csv" 100 60
    curl -sN "${URL}api/events" > "$WORK/page.txt" 2>/dev/null &  # a page open
    ALL_PIDS+=($!)
    for t in $(seq 100); do [ "$(grep -c '^data: ' "$WORK/page.txt")" -ge 3 ] && break; sleep 0.1; done
    [ "$(grep -c '^data: ' "$WORK/page.txt")" -ge 3 ] || fail "the page got no frames"
    kill -KILL "$MON"
    killed_at=$(($(wc -l < "$out/truth.csv") - 1))
    run_ends
    clean_run_shm  # a killed participant leaves its shared-memory files
    [ "$killed_at" -lt 1700 ] || fail "the monitor was killed at step $killed_at: not mid-run"
    echo "the monitor was SIGKILLed at step $killed_at of 1800"
    ;;
  *) fail "unknown mode $mode" ;;
esac

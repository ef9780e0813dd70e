#!/usr/bin/env bash
# gyro-tap, an observer, on a running co-simulation: it must never change or hold up the
# run. tap_run.sh BIN DOMAIN WORK MODE, MODE one of
#   before    a tap attached before the run (--every 100)
#   midrun    a tap attached mid-run (once per second, with the real-time factor)
#   reattach  a tap attached mid-run, stopped (SIGTERM) and attached again
#   kill      a tap attached mid-run and SIGKILLed mid-run
#   three     three taps at once: the run's reports, the runs on the domain, the status topic
#   malformed a tap watching a run into whose partition gyro-intruder publishes malformed
#             Status samples: it reports each once on stderr (escaped), ignores it, goes on
# Every time: the four services exit 0, the run's files equal gyro-sim's bit for bit, and
# what the tap printed shows the members and the steps advancing, each step's time and
# alpha..delta equal to truth.csv's (tap_check.py); a tap that saw the run end exits 0.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
mode="${1:?usage: tap_run.sh BIN DOMAIN WORK before|midrun|reattach|kill|three}"

# 1800 steps at 40 x real time: 4.5 s, time for a tap to join (discovery takes up to a second
# here, more under load) and see every member (each re-announces itself every 1.25 s; a tap
# that is there first still misses what a member said before its writer matched the tap's
# best-effort reader: an unpaced run of 0.3 s showed no trajectory once in CI); 18 s at 10 x
# for two taps one after the other, 9 s at 20 x for the intruder and for a tap joining at step
# 300 (under ASan its discovery took so long that it saw one report before the end at 40 x).
pace=40
case "$mode" in malformed|midrun) pace=20 ;; esac
[ "$mode" = reattach ] && pace=10
scenario="$WORK/paced.yaml"
edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: $pace"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
run_id=$((RANDOM * 32768 + RANDOM + 1))   # small enough for the shell's printf
out="$WORK/run"

declare -A TAP  # name -> pid
# start_tap NAME ARGS...: gyro-tap through its launch script; stdout in WORK/NAME.out.
start_tap() {
  local name="$1"
  shift
  "$LAUNCH/tap.sh" --domain "$DOMAIN" "$@" > "$WORK/$name.out" 2> "$WORK/$name.err" &
  TAP[$name]=$!
  ALL_PIDS+=($!)
  shm_track "$SHM_TRACK" "$!"
}
# wait_tap NAME EXPECTED_CODE TIMEOUT_S [WARNINGS]: the tap exits with that code in time, and
# warns of nothing unless WARNINGS is given.
wait_tap() {
  local name="$1" want="$2" timeout="$3" warnings="${4:-}" t code=0
  for t in $(seq $((timeout * 10))); do exited "${TAP[$name]}" && break; sleep 0.1; done
  exited "${TAP[$name]}" || fail "tap $name still running after ${timeout} s: $(tail -n 3 "$WORK/$name.out")"
  wait "${TAP[$name]}" || code=$?
  [ "$code" -eq "$want" ] || fail "tap $name exited $code, expected $want: $(cat "$WORK/$name.err")"
  if [ -z "$warnings" ] && grep -q "warning" "$WORK/$name.err"; then fail "tap $name warned: $(cat "$WORK/$name.err")"; fi
  echo "tap $name exited $code"
}
# wait_tap_members NAME TIMEOUT_S: until the tap has printed three reports and one showing all
# four members (each re-announces its status at least every 1.25 s).
wait_tap_members() {
  local t
  for t in $(seq $(($2 * 10))); do
    if [ "$(wc -l < "$WORK/$1.out")" -ge 4 ] &&
       grep -Eq '^([^,]*,){9}[A-Z]+,-?[0-9]+,[A-Z]+,-?[0-9]+,[A-Z]+,-?[0-9]+,[A-Z]+,-?[0-9]+$' "$WORK/$1.out"; then
      return 0
    fi
    sleep 0.1
  done
  fail "tap $1 showed no three reports, one with all four members, within $2 s: $(cat "$WORK/$1.out" "$WORK/$1.err")"
}
check_tap() {
  python3 "$TESTS/tap_check.py" "$WORK/$1.out" "$out" "${@:2}" || fail "what tap $1 printed is wrong (above)"
}
# run_ends: the four services exit 0 with gyro-sim's files.
run_ends() {
  wait_all 120
  local s
  for s in trajectory plant correction logger; do
    [ "${CODE[$s]}" -eq 0 ] || { tail -n 20 "$out"/logs/*.log >&2; fail "$s exited with ${CODE[$s]}"; }
  done
  same_tables "$out" "$WORK/local"
  echo "the run completed; its files equal gyro-sim's"
}

case "$mode" in
  before)
    start_tap a --run-id "$run_id" --csv --every 100
    sleep 1
    start_run "$out" "$scenario" "$run_id"
    run_ends
    wait_tap a 0 20
    check_tap a --every 100 --min-rows 10 --finished
    ;;
  midrun)
    start_run "$out" "$scenario" "$run_id"
    wait_rows "$out/truth.csv" 300 60
    start_tap a --run-id "$run_id" --csv
    run_ends
    wait_tap a 0 20
    check_tap a --min-rows 2 --min-step 300 --finished --rtf-max "$pace"
    ;;
  reattach)
    start_run "$out" "$scenario" "$run_id"
    wait_rows "$out/truth.csv" 100 60
    start_tap a --run-id "$run_id" --csv --every 50
    wait_tap_members a 10
    kill -TERM "${TAP[a]}"
    wait_tap a 143 20
    check_tap a --every 50 --min-rows 3 --min-step 100
    stopped_at=$(($(wc -l < "$out/truth.csv") - 1))
    [ "$stopped_at" -lt 1700 ] || fail "tap a was stopped at step $stopped_at: not mid-run"
    start_tap b --run-id "$run_id" --csv --every 50
    run_ends
    wait_tap b 0 20
    check_tap b --every 50 --min-rows 4 --min-step "$stopped_at" --finished
    ;;
  kill)
    start_run "$out" "$scenario" "$run_id"
    wait_rows "$out/truth.csv" 100 60
    start_tap a --run-id "$run_id" --csv --every 50
    wait_tap_members a 10
    kill -KILL "${TAP[a]}"
    killed_at=$(($(wc -l < "$out/truth.csv") - 1))
    wait_tap a 137 20
    run_ends
    clean_run_shm  # a killed participant leaves its shared-memory files
    [ "$killed_at" -lt 1700 ] || fail "the tap was killed at step $killed_at: not mid-run"
    check_tap a --every 50 --min-rows 3 --min-step 100
    echo "the tap was SIGKILLed at step $killed_at of 1800"
    ;;
  three)
    start_tap a --run-id "$run_id" --csv --every 100
    start_tap runs --csv
    start_tap status --run-id "$run_id" --topic status
    sleep 1
    start_run "$out" "$scenario" "$run_id"
    run_ends
    wait_tap a 0 20
    wait_tap status 0 20
    kill -TERM "${TAP[runs]}"  # the runs on a domain: listed until stopped
    wait_tap runs 143 20
    check_tap a --every 100 --min-rows 10 --finished
    id="$(printf '0x%016x' "$run_id")"
    # Under way: each member RUNNING or already DONE (the trajectory runs ahead and may be DONE
    # before the correction computer's first re-announcement; seen under ASan).
    on='(RUNNING|DONE)'
    grep -Eq "^[0-9.]+,$id,4,[0-9]+,1800,trajectory:$on;plant:$on;correction:$on;logger:RUNNING\$" \
      "$WORK/runs.out" || fail "the runs' list never shows run $id with its four members under way: $(cat "$WORK/runs.out")"
    for role in trajectory plant correction logger; do
      grep -Eq "run $id  $role +(READY|RUNNING) +step -?[0-9]+ of 1800  gyro-$role@" "$WORK/status.out" ||
        fail "the status topic tap never shows the $role: $(cat "$WORK/status.out")"
    done
    grep -Eq "run $id  logger +FINISHED +step 1800 of 1800" "$WORK/status.out" ||
      fail "the status topic tap does not show the logger's FINISHED"
    echo "three taps at once: reports, the runs on the domain, the status topic"
    ;;
  malformed)
    INTRUDER="$BIN/../tests/gyro-intruder"
    [ -x "$INTRUDER" ] || fail "$INTRUDER not built"
    declare -A expect=(
      [role]="unknown role 7" [state]="unknown state 42" [step-negative]="step -5 "
      [step-huge]="step 1000000000000 " [instance-empty]="instance '' of 0 characters"
      [instance-control]="instance 'gyro-\\x1b[2J\\x1b]0;owned\\x07\\x0d\\x0aFAKE: ok\\x7f\\x01\\x1b[31m@evil:1'")
    start_tap a --run-id "$run_id" --csv --every 100
    sleep 1
    start_run "$out" "$scenario" "$run_id"
    wait_rows "$out/truth.csv" 100 60
    # Each malformed sample from a writer of its own, sent once the four members' status
    # readers and the tap's have matched it (malformed_status.sh). Best effort: a sample the
    # writer sends before the tap's reader has matched the writer in turn is lost (seen under
    # a load of 10 on 2 cores), so the kinds the tap has not reported are sent again, by new
    # writers, up to three times.
    missing=(role state step-negative step-huge instance-empty instance-control)
    for attempt in 1 2 3; do
      kinds="$(IFS=,; echo "${missing[*]}")"
      FASTRTPS_DEFAULT_PROFILES_FILE="$REPO/deploy/profiles/local.xml" "$INTRUDER" --domain "$DOMAIN" \
        --run-id "$run_id" --duration 30 --readers 5 --status-malformed "$kinds" \
        > "$WORK/intruder.$attempt.log" 2>&1 || fail "gyro-intruder failed: $(cat "$WORK/intruder.$attempt.log")"
      sleep 0.5
      left=()
      for kind in "${missing[@]}"; do grep -qF -- "${expect[$kind]}" "$WORK/a.err" || left+=("$kind"); done
      missing=("${left[@]}")
      [ ${#missing[@]} -eq 0 ] && break
      echo "attempt $attempt: the tap did not get ${missing[*]}"
    done
    exited "${PID[logger]}" && fail "the run ended before every malformed sample was sent: not mid-run"
    [ ${#missing[@]} -eq 0 ] || fail "the tap never reported ${missing[*]}: $(cat "$WORK/a.err")"
    run_ends
    wait_tap a 0 20 warnings
    check_tap a --every 100 --min-rows 10 --finished
    cat "$WORK/a.err"
    grep -v "^gyro-tap: warning: topic 'gyrocosim/status': ignored a sample of writer [0-9a-f]\{32\} (says it is '" \
      "$WORK/a.err" && fail "the tap's stderr has other lines than its warnings (above)"
    dup="$(grep -o "writer [0-9a-f]\{32\}" "$WORK/a.err" | sort | uniq -d)"
    [ -z "$dup" ] || fail "the tap reported a sender twice: $dup"
    bad="$(LC_ALL=C grep -naP '[\x00-\x08\x0b-\x1f\x7f]' "$WORK/a.out" "$WORK/a.err" | head -n 3 | cat -v)" || true
    [ -z "$bad" ] || fail "the tap printed raw control characters (shown by cat -v): $bad"
    echo "the tap reported each malformed sample once, escaped, and watched the run to its end"
    ;;
  *) fail "unknown mode $mode" ;;
esac

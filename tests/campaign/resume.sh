#!/usr/bin/env bash
# Resume after a kill at several moments (distributed points, paced to last a few seconds):
#  A. the runner SIGKILLed while two points run: their runs stop by themselves (nothing of
#     the campaign is left on the domain), and --resume runs what had not completed;
#  B. one point's plant SIGKILLed mid-run: that point is recorded as interrupted with the
#     reason, the others go on; the campaign ends unfinished (exit 1); --resume reruns that
#     point only;
#  C. a completed point's truth.csv torn afterwards and another's point.json lost (a kill
#     between its last row and its record): --resume verifies, reruns those two, keeps the
#     third.
# Each time every point ends completed, campaign.csv has one row per point, and every point's
# tables equal gyro-sim's on its scenario.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
two_domains

paced="$WORK/paced.yaml"
edit_scenario "$TINY" "$paced" "pace: fast=>pace: 20"
file="$WORK/resume.yaml"
write_campaign "$file" distributed "  vehicle.instruments.speed_bias: {values: [-0.5, 0, 0.5]}"
sed -i "s|^scenario: .*|scenario: $paced|" "$file"

# start_campaign OUT: the runner in the background (RUNNER: its pid).
start_campaign() {
  "$PY" "$REPO/deploy/campaign/runner.py" "$file" --out "$1" --concurrency 2 --domain "$DOMAIN" > "$1.log" 2>&1 &
  RUNNER=$!
  ALL_PIDS+=($RUNNER)
}
# resume_ok OUT: --resume ends with every point completed, each equal gyro-sim's run.
resume_ok() {
  campaign --resume "$1" --concurrency 2 --domain "$DOMAIN" > "$1.resume.log" 2>&1 || fail "resume $1: $(cat "$1.resume.log")"
  [ "$(statuses "$1")" = "completed completed completed" ] || fail "after resume $1: $(statuses "$1")"
  [ "$(($(wc -l < "$1/campaign.csv") - 1))" -eq 3 ] || fail "$1/campaign.csv does not have 3 rows"
  same_as_gyro_sim "$1"
}
stamp() { stat -c %Y.%i "$1"/points/000"$2"/point.json 2>/dev/null || echo none; }
# no_process_left OUT: within 30 s no process of that campaign runs (its points nor their services).
no_process_left() {
  local t
  for t in $(seq 300); do
    [ -z "$(on_domain)" ] && [ -z "$(pgrep -f -- "$1/points/|point.py $1 ")" ] && return 0
    sleep 0.1
  done
  fail "processes of the killed campaign still run: $(pgrep -f -- "$1/points/|point.py $1 |--domain $DOMAIN( |\$)" | xargs -r ps -o pid,args -p)"
}

# A. The runner killed while its first two points step.
a="$WORK/a"
start_campaign "$a"
wait_rows "$a/points/0000/truth.csv" 20 60
wait_rows "$a/points/0001/truth.csv" 20 60
kill -KILL "$RUNNER"
wait "$RUNNER" 2>/dev/null || true
no_process_left "$a"
echo "A: runner killed; the points' runs stopped by themselves: $(cat "$a"/points/*/point.json 2>/dev/null | grep -o '"status": "[a-z]*"' | tr '\n' ' ')"
resume_ok "$a"

# B. A point's plant killed mid-run.
b="$WORK/b"
start_campaign "$b"
wait_rows "$b/points/0000/truth.csv" 20 60
plant="$(pgrep -f -- "gyro-plant .*points/0000/scenario.yaml" | head -n 1)"
[ -n "$plant" ] || fail "B: no plant of point 0000"
kill -KILL "$plant"
code=0
wait "$RUNNER" || code=$?
[ "$code" -eq 1 ] || fail "B: the campaign exited $code, expected 1 (a point not run to an end): $(cat "$b.log")"
[ "$(statuses "$b")" = "interrupted completed completed" ] || fail "B: $(statuses "$b")"
grep -q '"reason": "exit 1: .*plant' "$b/points/0000/point.json" || fail "B: no reason naming the plant: $(cat "$b/points/0000/point.json")"
clean_run_shm
kept="$(stamp "$b" 1) $(stamp "$b" 2)"
resume_ok "$b"
[ "$(stamp "$b" 1) $(stamp "$b" 2)" = "$kept" ] || fail "B: resume reran completed points"
echo "B: plant killed; that point interrupted, rerun alone by --resume"

# C. Torn files of completed points.
truncate -s -7 "$b/points/0001/truth.csv"
rm "$b/points/0002/point.json"
kept="$(stamp "$b" 0)"
resume_ok "$b"
grep -q "point 0001: was completed, but truth.csv has" "$b.resume.log" || fail "C: the torn truth.csv was not reported: $(cat "$b.resume.log")"
grep -q "1 completed (verified), 0 failed kept, 2 to run" "$b.resume.log" || fail "C: $(cat "$b.resume.log")"
[ "$(stamp "$b" 0)" = "$kept" ] || fail "C: resume reran the intact point"
echo "C: a torn table and a lost point.json found and rerun, the intact point kept"

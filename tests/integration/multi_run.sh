#!/usr/bin/env bash
# Runs share a domain (README, "QoS and transport"): four co-simulations at once on this
# test's one domain, each in the DDS partition of its run id: two of the same scenario
# (another --run-id each) and two of other scenarios. Paced to last about 8 s each, so
# that all four step at the same time (checked). Every run completes and its tables equal
# its gyro-sim run's bit for bit, and a tap (gyro-tap without --run-id) lists all four,
# each with its four members. Prints the time the four took.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

# name|scenario|pace (about 8 s of wall time each)
runs=(
  "a|flight_short|22"
  "b|flight_short|22"
  "rotor|single_rotor_short|30"
  "loss|packet_loss|4"
)
declare -A RUN_ID
for r in "${runs[@]}"; do
  IFS='|' read -r name base pace <<< "$r"
  scenario="$WORK/$name.yaml"
  edit_scenario "$SCENARIOS/$base.yaml" "$scenario" "pace: fast=>pace: $pace"
  "$BIN/gyro-sim" "$scenario" --out "$WORK/$name.local" > "$WORK/$name.local.log" 2>&1 ||
    fail "gyro-sim $name: $(cat "$WORK/$name.local.log")"
  RUN_ID[$name]="$(new_run_id)"
done

# start_run keeps one run's processes in PID (by role); the four runs' go into ALL, by
# run and role, and back into PID for wait_all.
declare -A ALL
"$LAUNCH/tap.sh" --domain "$DOMAIN" --csv > "$WORK/tap.out" 2> "$WORK/tap.err" &
tap=$!
ALL_PIDS+=($tap)
shm_track "$SHM_TRACK" "$tap"
begin=$(date +%s.%N)
for r in "${runs[@]}"; do
  IFS='|' read -r name _ _ <<< "$r"
  start_run "$WORK/$name" "$WORK/$name.yaml" "${RUN_ID[$name]}"
  for s in "${!PID[@]}"; do ALL[$name.$s]="${PID[$s]}"; done
done

# All four step at the same time: each has recorded a row while no logger has exited yet.
for r in "${runs[@]}"; do
  IFS='|' read -r name _ _ <<< "$r"
  wait_rows "$WORK/$name/truth.csv" 1 60
done
for r in "${runs[@]}"; do
  IFS='|' read -r name _ _ <<< "$r"
  exited "${ALL[$name.logger]}" && fail "run $name ended before all four were stepping: they did not run at once"
done
echo "all four runs stepping at once on domain $DOMAIN"
# The tap sees the runs come and lists them (CSV: time,run id,members,step,steps,states)
# until it is stopped; each run must appear with its four members.
for t in $(seq 100); do
  missing=""
  for r in "${runs[@]}"; do
    IFS='|' read -r name _ _ <<< "$r"
    grep -Eq "^[0-9.]+,$(printf '0x%016x' "${RUN_ID[$name]}"),4," "$WORK/tap.out" || missing="$missing $name"
  done
  [ -z "$missing" ] && break
  exited "$tap" && break
  sleep 0.1
done
[ -z "$missing" ] || fail "the tap does not list run(s)$missing with four members: $(cat "$WORK/tap.out" "$WORK/tap.err")"
kill -TERM "$tap"
code=0
wait "$tap" || code=$?
[ "$code" -eq 143 ] || fail "the tap exited with $code on SIGTERM, expected 143: $(cat "$WORK/tap.err")"
! grep warning "$WORK/tap.err" || fail "the tap warned (above)"
echo "a tap lists the four runs: $(cut -d, -f2 "$WORK/tap.out" | grep '^0x' | sort -u | tr '\n' ' ')"

PID=()
for k in "${!ALL[@]}"; do PID[$k]="${ALL[$k]}"; done
wait_all 180
end=$(date +%s.%N)
for k in "${!CODE[@]}"; do
  [ "${CODE[$k]}" -eq 0 ] || fail "$k exited with ${CODE[$k]}: $(cat "$WORK/${k%%.*}/logs/${k#*.}.log")"
done
for r in "${runs[@]}"; do
  IFS='|' read -r name base _ <<< "$r"
  same_tables "$WORK/$name.local" "$WORK/$name"
  wall="$(python3 -c 'import json,sys; print("%.1f" % json.load(open(sys.argv[1]))["wall_s"])' "$WORK/$name/summary.json")"
  echo "run $name ($base, run id $(printf '0x%x' "${RUN_ID[$name]}")): $(rows "$WORK/$name") rows in $wall s, equal to gyro-sim's"
done
# No service of a run ever heard of another: partitions keep the runs apart before any
# sample is sent, so no log names another run's id.
for r in "${runs[@]}"; do
  IFS='|' read -r name _ _ <<< "$r"
  for o in "${runs[@]}"; do
    IFS='|' read -r other _ _ <<< "$o"
    [ "$other" = "$name" ] && continue
    theirs="$(printf '0x%x' "${RUN_ID[$other]}")"
    ! grep -l "$theirs" "$WORK/$name"/logs/*.log || fail "run $name's services name run $other ($theirs)"
  done
done
awk -v b="$begin" -v e="$end" -v d="$DOMAIN" 'BEGIN { printf "four runs at once on domain %s took %.1f s (first start to last exit)\n", d, e - b }'

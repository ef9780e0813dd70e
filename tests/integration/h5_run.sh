#!/usr/bin/env bash
# run.h5 on real runs (h5_check.py: every value bit-equal to the CSV's, units, dtypes,
# compression, the root's attributes as summary.json says). MODE:
#   contents     gyro-sim (completed, and a singular plant: failed) and a distributed run;
#                h5dump reads the file; output.formats [csv] writes no run.h5, [hdf5] no CSV
#                and the same run.h5 data
#   kill_logger  a paced run whose logger is SIGKILLed mid-run: h5py (SWMR) and h5dump open
#                run.h5, its rows are a prefix of the CSV's and hold every row the CSV held
#                0.5 s before the kill; status still "running"
#   failed       a paced run whose correction computer is SIGKILLed: the logger's failure
#                path closes run.h5 with status failed and summary.json's error
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
mode="${1:?usage: h5_run.sh BIN DOMAIN WORK contents|kill_logger|failed}"
PY=/usr/bin/python3   # Debian's, with python3-h5py
check_h5() { "$PY" "$TESTS/h5_check.py" "$@" || fail "run.h5 of $1 does not match (see above)"; }

# dump RUN_DIR: h5dump reads every dataset's header and the step column.
dump() {
  local f="$1/run.h5" n
  n=$(h5dump -H "$f" | grep -c '^ *DATASET "') || fail "h5dump cannot read $f"
  [ "$n" -eq 25 ] || fail "h5dump lists $n datasets in $f, expected 25 (6 + 5 + 6 + 8 columns)"
  h5dump -d /truth/step "$f" > "$WORK/dump.txt" || fail "h5dump cannot read /truth/step of $f"
  grep -q '(0): 0, 1, 2' "$WORK/dump.txt" || fail "h5dump's /truth/step of $f: $(head -20 "$WORK/dump.txt")"
  echo "h5dump reads $f ($n datasets)"
}

case "$mode" in
contents)
  scenario="$SCENARIOS/flight_short.yaml"
  "$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
  check_h5 "$WORK/local" --status completed
  dump "$WORK/local"
  ! "$BIN/gyro-sim" "$SCENARIOS/plant_singular.yaml" --out "$WORK/singular" > "$WORK/singular.log" 2>&1 ||
    fail "gyro-sim did not fail on the singular plant"
  check_h5 "$WORK/singular" --status failed
  distributed "$scenario" "$WORK/dds" "logger plant correction trajectory"
  same_tables "$WORK/local" "$WORK/dds"
  check_h5 "$WORK/dds" --status completed
  dump "$WORK/dds"
  { cat "$scenario"; echo "output: {formats: [csv]}"; } > "$WORK/csv.yaml"
  "$BIN/gyro-sim" "$WORK/csv.yaml" --out "$WORK/csv" > "$WORK/csv.log" 2>&1 || fail "gyro-sim [csv]: $(cat "$WORK/csv.log")"
  [ ! -e "$WORK/csv/run.h5" ] || fail "output.formats [csv] wrote run.h5"
  same_tables "$WORK/local" "$WORK/csv"
  edit_scenario "$WORK/csv.yaml" "$WORK/hdf5.yaml" "formats: [csv]=>formats: [hdf5]"
  distributed "$WORK/hdf5.yaml" "$WORK/hdf5" "logger plant correction trajectory"
  ls "$WORK/hdf5"/*.csv > /dev/null 2>&1 && fail "output.formats [hdf5] wrote CSV files: $(ls "$WORK/hdf5")"
  "$PY" - "$WORK/local/run.h5" "$WORK/hdf5/run.h5" <<'EOF' || fail "the [hdf5]-only run.h5 differs from gyro-sim's"
import sys, h5py, numpy as np
a, b = (h5py.File(p, "r") for p in sys.argv[1:])
for t in a:
    for c in a[t]:
        assert a[t][c].dtype == b[t][c].dtype and a[t][c][:].tobytes() == b[t][c][:].tobytes(), f"{t}/{c}"
assert b.attrs["status"] == "completed", b.attrs["status"]
print("the [hdf5]-only distributed run.h5 holds gyro-sim's values, bit for bit")
EOF
  ;;
kill_logger | failed)
  "$BIN/gyro-sim" "$SCENARIOS/flight_short.yaml" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
  scenario="$WORK/paced.yaml"   # 180 s at 20 x real time: 9 s
  edit_scenario "$SCENARIOS/flight_short.yaml" "$scenario" "pace: fast=>pace: 20"
  out="$WORK/run"
  start_run "$out" "$scenario" "$(new_run_id)"
  wait_rows "$out/truth.csv" 600 30
  victim=logger
  [ "$mode" = failed ] && victim=correction
  seen=$(($(wc -l < "$out/truth.csv") - 1))
  sleep 0.5
  kill -KILL "${PID[$victim]}"
  wait_all 60
  clean_run_shm
  [ "${CODE[$victim]}" -eq 137 ] || fail "$victim exited with ${CODE[$victim]}, expected 137 (SIGKILL)"
  check_tables "$out" "$WORK/local"
  if [ "$mode" = kill_logger ]; then
    [ ! -e "$out/summary.json" ] || fail "a SIGKILLed logger wrote summary.json"
    check_h5 "$out" --killed | tee "$WORK/check.txt"
    h5_rows=$(awk '$1 == "truth:" {print $2}' "$WORK/check.txt")
    [ "$h5_rows" -ge "$seen" ] ||
      fail "run.h5 has $h5_rows truth rows; the CSV had $seen 0.5 s before the kill (each flush writes both)"
    # h5dump opens a file whose SWMR writer died once h5clear has cleared the superblock's marks.
    h5clear -s "$out/run.h5" || fail "h5clear -s failed on $out/run.h5"
    dump "$out"
    check_h5 "$out" --killed > /dev/null
  else
    [ "${CODE[logger]}" -ne 0 ] || fail "the logger exited 0 after the correction computer was killed"
    check_h5 "$out" --status failed
    grep -q correction <("$PY" -c "import h5py,sys; print(h5py.File(sys.argv[1],'r').attrs['error'])" "$out/run.h5") ||
      fail "run.h5's error does not name the correction computer"
    dump "$out"
  fi
  ;;
*) fail "unknown mode $mode" ;;
esac

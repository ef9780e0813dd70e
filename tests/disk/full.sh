#!/usr/bin/env bash
# A full disk (issue 19): the run directory on a small tmpfs that this test mounts, its free
# space set page by page with a filler file, so that the disk fills at a chosen moment.
#   full.sh BIN DOMAIN WORK sim     gyro-sim, free space swept from nothing to enough: the
#                                   summary's reservation fails (no summary, a clear message),
#                                   a header, the first rows, mid-run, the final flush; then
#                                   it completes
#   full.sh BIN DOMAIN WORK logger  the logger of a distributed run at three of those moments
#                                   (first rows, mid-run, the last flush); the others stop
# Every run is checked by check_full.py (complete rows, four tables at summary.json's
# last_step, a prefix of gyro-sim's reference; run.h5 no longer than the CSVs; summary.json
# failed naming the file and ENOSPC, which the program's first message names too).
# Needs root (mount); exits 77, saying so, only where a tmpfs cannot be mounted.
mnt="$3/mnt"
# A mount of an earlier run of this test that was killed: ours, so it goes.
mountpoint -q "$mnt" 2> /dev/null && umount "$mnt"
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
# Under ASan (deploy/test.sh's second stage): HDF5's own leak when a close fails (lsan.supp).
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lsan.supp"
mode="${1:?usage: full.sh BIN DOMAIN WORK sim|logger}"
DISK="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
SCENARIO="$SCENARIOS/flight_short.yaml"   # 1800 steps: gyro-sim flushes at step 1023 and at the end
PAGE=4096

mkdir -p "$mnt"
if ! mount -t tmpfs -o size=8m,mode=0755 tmpfs "$mnt" 2> "$WORK/mount.err"; then
  echo "SKIP: cannot mount a tmpfs here ($(tr '\n' ' ' < "$WORK/mount.err")): the disk-full tests need root (CAP_SYS_ADMIN)"
  exit 77
fi
CLEANUP+=("umount '$mnt'")

"$BIN/gyro-sim" "$SCENARIO" --out "$WORK/reference" > "$WORK/reference.log" 2>&1 ||
  fail "gyro-sim (reference): $(cat "$WORK/reference.log")"

# leave_free PAGES: the filler takes every page of the tmpfs but PAGES.
leave_free() {
  rm -rf "$mnt/r" "$mnt/filler"
  local avail
  avail=$(stat -f -c '%a' "$mnt")
  [ "$avail" -gt "$1" ] || fail "the tmpfs has only $avail pages free, $1 asked"
  fallocate -l $(((avail - $1) * PAGE)) "$mnt/filler"
  [ "$(stat -f -c '%a' "$mnt")" -eq "$1" ] || fail "could not leave $1 pages free: $(stat -f -c '%a' "$mnt")"
}
free_pages() { stat -f -c '%a' "$mnt"; }

# check RUN_DIR STDERR: prints "<class> <rows>" (check_full.py).
check() {
  if [ -s "$1/summary.json" ] && ! grep -q '"rows": 0,' "$1/summary.json"; then
    python3 "$TESTS/verify_tables.py" "$1" "$WORK/reference" > "$WORK/verify.txt" 2>&1 ||
      fail "the tables of $1 are not valid: $(cat "$WORK/verify.txt")"
  fi
  /usr/bin/python3 "$DISK/check_full.py" "$1" "$WORK/reference" "$2" || fail "$1 (stderr: $(head -3 "$2"))"
}

# sim_at PAGES: gyro-sim with PAGES free; prints "<class> <rows>".
sim_at() {
  leave_free "$1"
  local code=0
  "$BIN/gyro-sim" "$SCENARIO" --out "$mnt/r" > "$WORK/sim.out" 2> "$WORK/sim.err" || code=$?
  local result
  result=$(check "$mnt/r" "$WORK/sim.err") || exit 1
  case "$result" in
  completed*) [ "$code" -eq 0 ] || fail "gyro-sim exited $code on a completed run" ;;
  *) [ "$code" -eq 1 ] || fail "gyro-sim exited $code with $result, expected 1: $(cat "$WORK/sim.err")" ;;
  esac
  echo "$result"
}

# What a completed run takes: the pages free before minus after, plus what the summary left
# of its reservation (freed at its end).
leave_free 2000
sim_at 2000 > /dev/null || exit 1
need=$((2000 - $(free_pages)))
echo "a completed gyro-sim run takes $need pages"

case "$mode" in
sim)
  declare -A seen
  first_rows="" last_fail=""
  # The moments (free pages: what fails, measured): 0 and 4 the summary's reservation (5
  # pages), 5 truth.csv's header, 8 vehicle.csv's, 9 and 12 run.h5's creation, 16-88 the
  # first rows; then mid-run; then every 3 pages from what a run leaves used until one
  # completes (at its peak a run takes a few pages more: the summary's unused reservation,
  # HDF5's own).
  for pages in 0 4 5 8 9 12 16 88 $(seq 136 48 $((need - 8))) $(seq $need 3 $((need + 45))); do
    [ -n "${seen[completed]:-}" ] && break
    result=$(sim_at "$pages") || exit 1
    echo "$pages pages free: $result ($(head -1 "$WORK/sim.err"))"
    class="${result% *}" rows="${result#* }"
    [ "$class" = failed ] && [ "$rows" -eq 0 ] && class=failed_first
    [ "$class" = failed ] && [ "$rows" -ge 1024 ] && last_fail="$pages $rows"
    [ "$class" = failed_first ] && [ -s "$mnt/r/truth.csv" ] && first_rows="$pages"
    seen[$class]=1
  done
  for class in reserve failed_first failed completed; do
    [ -n "${seen[$class]:-}" ] || fail "no run of the sweep ended as $class (${!seen[*]})"
  done
  [ -n "$first_rows" ] || fail "no run failed at its first rows with the headers written"
  [ -n "$last_fail" ] || fail "no run failed after its first flush (1024 rows), at the final one"
  echo "failed at the first rows (headers on disk) with $first_rows pages free; at the final flush with ${last_fail% *}"
  ;;
logger)
  # The moments, from gyro-sim's sweep: the first rows (16 pages: the summary's 5, a
  # header page each, run.h5's first pages; the first flush does not fit), mid-run, the
  # last flushes.
  for pages in 16 $((need / 2)) $((need - 2)); do
    out="$mnt/r"
    leave_free "$pages"
    mkdir -p "$WORK/logs"
    run_id="$(new_run_id)"
    PID=()
    for s in "${GYROCOSIM_ROLES[@]}"; do
      extra=()
      [ "$s" = logger ] && extra=(--out "$out")
      start "$s" "$WORK/logs/$s.log" "$SCENARIO" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
    done
    wait_all 90
    clean_run_shm
    result=$(check "$out" "$WORK/logs/logger.log") || exit 1  # check said why
    echo "$pages pages free: $result; the logger says first: $(grep -m1 . "$WORK/logs/logger.log")"
    case "$result" in
    completed*) fail "the logger completed with $pages pages free (gyro-sim needs $need)" ;;
    esac
    rows="${result#* }"
    [ "$pages" -ne 16 ] || [ "$rows" -lt 200 ] || fail "with 16 pages free the logger wrote $rows rows (its first flushes should not fit)"
    [ "$rows" -gt "${previous:--1}" ] || fail "with more free space ($pages pages) the logger wrote fewer rows ($rows) than before ($previous)"
    previous="$rows"
    [ "${CODE[logger]}" -eq 1 ] || fail "the logger exited ${CODE[logger]}, expected 1"
    for s in plant correction trajectory; do
      [ "${CODE[$s]}" -eq 2 ] || fail "$s exited ${CODE[$s]}, expected 2 (the logger failed): $(tail -3 "$WORK/logs/$s.log")"
    done
    if grep -q "steps went missing" "$WORK/logs/logger.log"; then fail "the logger blames missing steps: $(cat "$WORK/logs/logger.log")"; fi
    rm -rf "$WORK/logs"
  done
  ;;
*) fail "unknown mode $mode" ;;
esac

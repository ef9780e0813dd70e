#!/usr/bin/env bash
# A file system gone read-only mid-run (issue 19): gyro-sim writes onto a small ext4 image
# (loop device, errors=remount-ro) that this test makes; once truth.csv holds some rows the
# test makes ext4 record an error (/sys/fs/ext4/DEV/trigger_fs_error), and the kernel turns
# the file system read-only under the running program (emergency_ro), as after an I/O error.
# Then: gyro-sim fails (exit 1) and says first which table could not be written and why
# (EROFS) and that summary.json could not be written either; every table ends at a complete
# row, a prefix of the reference run's, all four at the step the message names (but those it
# says it could not cut back: see below).
# Needs root, loop devices and ext4; exits 77, saying so, only where they are missing.
work="$3"
mountpoint -q "$work/mnt" 2> /dev/null && umount "$work/mnt"  # left by a killed earlier run: ours
source "$(dirname "${BASH_SOURCE[0]}")/../integration/lib.sh"
# Under ASan (deploy/test.sh's second stage): HDF5's own leak when a close fails (lsan.supp).
export LSAN_OPTIONS="${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lsan.supp"
SCENARIO="$REPO/deploy/scenarios/aircraft-high-latitude.yaml"   # 36,000 steps: long enough to catch

mnt="$WORK/mnt"
mkdir -p "$mnt"
truncate -s 96M "$WORK/ext4.img"
mkfs.ext4 -q -F "$WORK/ext4.img" > "$WORK/mkfs.log" 2>&1 || { echo "SKIP: mkfs.ext4 failed: $(cat "$WORK/mkfs.log")"; exit 77; }
if ! mount -o loop,errors=remount-ro "$WORK/ext4.img" "$mnt" 2> "$WORK/mount.err"; then
  echo "SKIP: cannot mount a loop device here ($(tr '\n' ' ' < "$WORK/mount.err")): needs root and loop devices"
  exit 77
fi
CLEANUP+=("umount '$mnt'")
dev="$(basename "$(findmnt -n -o SOURCE "$mnt")")"
trigger="/sys/fs/ext4/$dev/trigger_fs_error"
[ -w "$trigger" ] || { echo "SKIP: $trigger is missing: this kernel cannot make ext4 fail on demand"; exit 77; }

"$BIN/gyro-sim" "$SCENARIO" --out "$WORK/reference" > "$WORK/reference.log" 2>&1 ||
  fail "gyro-sim (reference): $(cat "$WORK/reference.log")"

out="$mnt/r"
"$BIN/gyro-sim" "$SCENARIO" --out "$out" > "$WORK/sim.out" 2> "$WORK/sim.err" &
pid=$!
ALL_PIDS+=($pid)
for i in $(seq 1000); do
  [ -f "$out/truth.csv" ] && [ "$(stat -c %s "$out/truth.csv")" -gt 200000 ] && break
  exited "$pid" && break
  sleep 0.005
done
echo 1 > "$trigger"
code=0
wait "$pid" || code=$?
findmnt -n -o OPTIONS "$mnt" | grep -q 'ro' || fail "the file system did not go read-only: $(findmnt -n -o OPTIONS "$mnt")"
[ "$code" -eq 1 ] || fail "gyro-sim exited $code, expected 1 (did it finish before the file system went read-only?): $(cat "$WORK/sim.err")"
first="$(head -n 1 "$WORK/sim.err")"
echo "gyro-sim says: $first"
[[ "$first" == *"$out/"*": "*"Read-only file system"* ]] || fail "the first message does not name a file and EROFS: $first"
[[ "$first" == *"summary.json.tmp: cannot write the summary: Read-only file system"* ]] ||
  fail "the message does not say that summary.json could not be written: $first"
[ ! -e "$out/summary.json" ] || fail "summary.json was written on a read-only file system?"
# Where the kernel refused to cut a table back (a flush written, or half written, before the
# file system went read-only), gyro-sim says so, naming the table: it may end in part of a row
# or one flush beyond the others. Every other table ends at the step the message names.
last="$(sed -n 's/.*run failed (the tables end at step \([0-9]*\)).*/\1/p' <<< "$first")"
[ -n "$last" ] || fail "the message does not say at which step the tables end: $first"
mapfile -t torn < <(python3 - "$first" "$out" <<'PY'
import re, sys
message, out = sys.argv[1], sys.argv[2]
for t in ("truth", "measurements", "torques", "vehicle"):
    if re.search(re.escape(f"{out}/{t}.csv: ") + r"[^;]*; truncating it back[^;]*failed too: Read-only file system", message):
        print(f"{t}.csv")
PY
)
valid="$(python3 "$TESTS/verify_tables.py" "$out" "$WORK/reference" "${torn[@]/#/--torn=}")" ||
  fail "the tables are not valid (see above)"
echo "$valid"
for t in truth measurements torques vehicle; do
  # The last complete row's step, from the complete rows verify_tables counted (steps from 0).
  rows="$(grep -o "$t\.csv [0-9]* rows" <<< "$valid" | cut -d' ' -f2)"
  [ -n "$rows" ] || fail "verify_tables did not count $t.csv's rows: $valid"
  step=$((rows - 1))
  if [[ " ${torn[*]} " == *" $t.csv "* ]]; then
    [ "$step" -ge "$last" ] || fail "$t.csv (not cut back, as said) ends at step $step, before the tables' $last"
    echo "$t.csv could not be cut back (said so): its last complete row is step $step"
  else
    [ "$step" = "$last" ] || fail "$t.csv ends at step $step, the message says the tables end at $last"
  fi
done
[ "$last" -lt 36000 ] || fail "every step is on disk: the file system went read-only too late"
echo "the tables end at step $last, complete rows"

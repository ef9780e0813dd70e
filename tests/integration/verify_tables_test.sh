#!/usr/bin/env bash
# verify_tables_test.sh WORK: the checker the fault tests rely on must be able to fail. A
# valid prefix passes; a torn last row, a missing step, a NaN, a row of the wrong width,
# a row that differs from the reference and a summary that does not match the rows are
# each refused. No DDS.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
work="$1"
rm -rf "$work" && mkdir -p "$work/ref"
fail() { echo "FAIL: $*" >&2; exit 1; }
write_ref() {
  printf 'step,t,alpha,beta,gamma,delta\n0,0,1,2,3,4\n1,0.10000000000000001,1.5,2,3,4\n2,0.20000000000000001,1.25,2,3,4\n' > "$1/truth.csv"
  printf 'step,t,beta,gamma,psi_plus_alpha\n0,0,1,2,3\n1,0.10000000000000001,1,2,3\n2,0.20000000000000001,1,2,3\n' > "$1/measurements.csv"
  printf 'step,t,m_zeta,m_xstar,m_z,m_y1\n0,0,1,2,3,4\n1,0.10000000000000001,1,2,3,4\n2,0.20000000000000001,1,2,3,4\n' > "$1/torques.csv"
  printf 'step,t,lat,lon,vn,ve,course,speed\n0,0,1,2,3,4,5,6\n1,0.10000000000000001,1,2,3,4,5,6\n2,0.20000000000000001,1,2,3,4,5,6\n' > "$1/vehicle.csv"
}
write_ref "$work/ref"
# case NAME COMMAND...: a copy of the first two rows of the reference, damaged by COMMAND.
case_dir() {
  local d="$work/$1"
  mkdir -p "$d"
  for f in truth measurements torques vehicle; do head -n 3 "$work/ref/$f.csv" > "$d/$f.csv"; done
  echo "$d"
}
verify() { python3 "$here/verify_tables.py" "$@" > /dev/null 2>&1; }

d="$(case_dir good)"
verify "$d" "$work/ref" --min-rows 2 || fail "a valid prefix was refused"
verify "$d" "$work/ref" --complete && fail "--complete accepted 2 of 3 rows"
verify "$d" "$work/ref" --min-rows 3 && fail "--min-rows 3 accepted 2 rows"
summary() { echo "{\"status\": \"failed\", \"last_step\": $1, \"rows\": $2, \"simulated_s\": $3, \"samples_per_topic\": {\"records\": $4}}" > "$d/summary.json"; }
summary 1 2 0.1 2
verify "$d" "$work/ref" --status failed || fail "a matching summary was refused"
verify "$d" "$work/ref" --status completed && fail "the wrong status was accepted"
summary 1 2 0.1 3
verify "$d" "$work/ref" --status failed && fail "a sample received but not on disk was accepted"
summary 1 3 0.1 2
verify "$d" "$work/ref" --status failed && fail "rows 3 accepted for 2 rows on disk"
summary 1 2 0.2 2
verify "$d" "$work/ref" --status failed && fail "simulated_s 0.2 accepted for tables that end at t = 0.1"

d="$(case_dir torn)"; printf '2,0.2000' >> "$d/truth.csv"
verify "$d" "$work/ref" && fail "a torn last row was accepted"
d="$(case_dir gap)"; sed -i '2d' "$d/torques.csv"
verify "$d" "$work/ref" && fail "a missing step was accepted"
d="$(case_dir nan)"; sed -i 's/^1,0.10000000000000001,1,2,3$/1,0.10000000000000001,nan,2,3/' "$d/measurements.csv"
verify "$d" "$work/ref" && fail "a NaN was accepted"
d="$(case_dir width)"; sed -i 's/^1,\(.*\),6$/1,\1/' "$d/vehicle.csv"
verify "$d" "$work/ref" && fail "a short row was accepted"
d="$(case_dir differs)"; sed -i 's/^1,0.10000000000000001,1.5,/1,0.10000000000000001,1.75,/' "$d/truth.csv"
verify "$d" "$work/ref" && fail "a row that differs from the reference was accepted"
echo "PASS: verify_tables.py accepts a valid prefix and refuses each damage"

#!/usr/bin/env bash
# usage_errors.sh BIN_DIR WORK_DIR: every program answers a usage error (an unknown option,
# a missing value) with the one usage code of common/config/.../exit_codes.hpp and a
# message naming the option; no program starts anything. No DDS.
set -uo pipefail
bin="$1" work="$2"
rm -rf "$work" && mkdir -p "$work"
scenario="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/scenarios/flight_short.yaml"
fail() { echo "FAIL: $*" >&2; exit 1; }
# kExitUsage, read from the header (it may name another code of the table).
usage_code="$(python3 - "$(dirname "${BASH_SOURCE[0]}")/../../common/config/include/gyrocosim/config/exit_codes.hpp" <<'PY'
import re, sys
codes = dict(re.findall(r"inline constexpr int (\w+) = (\w+);", open(sys.argv[1]).read()))
code = codes["kExitUsage"]
print(codes.get(code, code))
PY
)" || fail "could not read kExitUsage from exit_codes.hpp"

# expect PROGRAM TEXT ARGS...: PROGRAM ARGS exits usage_code and says TEXT on stderr.
expect() {
  local program="$1" text="$2" code=0
  shift 2
  "$bin/$program" "$@" > "$work/out" 2> "$work/err" || code=$?
  [ "$code" -eq "$usage_code" ] || fail "$program $*: exit $code, expected $usage_code: $(cat "$work/err")"
  grep -qF -- "$text" "$work/err" || fail "$program $*: stderr does not say '$text': $(cat "$work/err")"
  echo "ok: $program $*: exit $code: $(head -n 1 "$work/err")"
}

for p in gyro-sim gyro-stability gyro-trajectory gyro-plant gyro-correction gyro-logger gyro-standalone-correction; do
  expect "$p" "--frobnicate" "$scenario" --frobnicate
done
expect gyro-sim "missing --out DIR" "$scenario"
expect gyro-stability "SCENARIO.yaml"
expect gyro-plant "no scenario file"
expect gyro-logger "--out DIR is required" "$scenario"
expect gyro-standalone-correction "--domain needs a value" "$scenario" --domain
for p in gyro-tap gyro-monitor; do  # observers: no scenario file
  expect "$p" "--frobnicate" --frobnicate
done
expect gyro-tap "--every 0: expected an integer in [1," --every 0
expect gyro-monitor "--listen needs a value" --listen
expect gyro-monitor "expected HOST:PORT" --listen nohost
echo "PASS: every program exits $usage_code on a usage error"

#!/usr/bin/env bash
# The gyrocompass performance suite (issue 15): the test conditions of IMO A.424(XI),
# ISO 22090-1 and IMO A.821(19) run as campaigns, judged against their figures.
#   deploy/approval.sh [--law LAW] [--out DIR] [--short] [--runner campaign|direct] [--concurrency N]
# Writes DIR/approval.md, approval.json, plots/ (default DIR runs/approval-<law>-<UTC time>).
# Builds if the programs are not there; GYROCOSIM_BIN_DIR=dir uses the programs there.
# README.md, "Approval suite".
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"
law=roitenberg1965 out=
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --law) [ $# -ge 2 ] || { echo "approval.sh: --law needs a value" >&2; exit 1; }; law="$2"; shift 2 ;;
    --out) [ $# -ge 2 ] || { echo "approval.sh: --out needs a value" >&2; exit 1; }; out="$2"; shift 2 ;;
    --short) args+=(--short); shift ;;
    --runner|--concurrency)
      [ $# -ge 2 ] || { echo "approval.sh: $1 needs a value" >&2; exit 1; }; args+=("$1" "$2"); shift 2 ;;
    *) echo "approval.sh: unknown option '$1' (--law LAW, --out DIR, --short, --runner campaign|direct, --concurrency N)" >&2
       exit 1 ;;
  esac
done
[ -n "$out" ] || out="$repo/runs/approval-$law-$(date -u +%Y%m%dT%H%M%SZ)"
"$here/setup.sh" >&2
if [ -z "${GYROCOSIM_BIN_DIR:-}" ]; then
  build="$repo/build"
  if [ ! -x "$build/bin/gyro-sim" ]; then
    echo "approval.sh: building gyro-sim in $build" >&2
    { [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release; } >&2
    cmake --build "$build" -j2 --target gyro-sim >&2
  fi
  export GYROCOSIM_BIN_DIR="$build/bin"
fi
exec /usr/bin/python3 "$here/approval/approval.py" --law "$law" --out "$out" "${args[@]}"

#!/usr/bin/env bash
# ctest bench.quick: deploy/bench.sh --quick on this build's programs, then the check that
# bench.json is complete. Times are not judged.
#   quick_test.sh BIN_DIR DOMAIN WORK_DIR
set -euo pipefail
[ $# -eq 3 ] || { echo "usage: $0 BIN_DIR DOMAIN WORK_DIR" >&2; exit 2; }
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
rm -rf "$3"
GYROCOSIM_BIN_DIR="$1" bash "$here/../../deploy/bench.sh" --quick --domain "$2" --out "$3/bench.json"
python3 "$here/check_bench_json.py" "$3/bench.json"

#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release) into build/, runs ctest.
# Usage: deploy/test.sh [extra ctest arguments, e.g. -R plant -L unit]
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/setup.sh"
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$repo" -B "$repo/build" -DCMAKE_BUILD_TYPE=Release > "$repo/build.configure.log" 2>&1 ||
  { cat "$repo/build.configure.log"; exit 1; }
cmake --build "$repo/build" -j"$jobs"
cd "$repo/build"
ctest --output-on-failure -j"$jobs" --timeout 900 "$@"

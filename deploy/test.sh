#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds (Release) into build/, runs ctest;
# then builds the project again with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-asan/ and runs the unit and integration tests there (not the soak and benchmark
# tests: they measure time and memory, which the sanitizers change; nor those labelled
# release-only in tests/CMakeLists.txt: repetitions of paths covered there).
# Usage: deploy/test.sh [extra ctest arguments for both stages, e.g. -R plant -L unit]
#   GYROCOSIM_SANITIZE_STAGE=0 leaves the sanitizer stage out.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$repo/deploy/setup.sh"
jobs="$(nproc 2>/dev/null || echo 2)"
begin=$(date +%s)
cmake -S "$repo" -B "$repo/build" -DCMAKE_BUILD_TYPE=Release > "$repo/build.configure.log" 2>&1 ||
  { cat "$repo/build.configure.log"; exit 1; }
cmake --build "$repo/build" -j"$jobs"
(cd "$repo/build" && ctest --output-on-failure -j"$jobs" --timeout 900 "$@")
echo "test.sh: Release suite passed in $(($(date +%s) - begin)) s"
[ "${GYROCOSIM_SANITIZE_STAGE:-1}" = 1 ] || exit 0

begin=$(date +%s)
asan="$repo/build-asan"
cmake -S "$repo" -B "$asan" -DCMAKE_BUILD_TYPE=Release -DGYROCOSIM_SANITIZE=ON > "$repo/build-asan.configure.log" 2>&1 ||
  { cat "$repo/build-asan.configure.log"; exit 1; }
cmake --build "$asan" -j"$jobs"
# Every report goes to a file (log_path), so that none can hide behind a test that expects
# a non-zero exit; any file there fails the stage. LeakSanitizer stays on.
# new_delete_type_mismatch=0: Fast DDS 2.9.1 itself (libfastrtps, not built here) deletes
# the StatisticsWriterImpl it allocates through a base of another size in
# ~RTPSWriter, on every data writer it deletes; the project's own code is kept free of
# that class of bug at compile time (-Wdelete-non-virtual-dtor in -Wall, -Werror).
reports="$asan/sanitizer-reports"
rm -rf "$reports" && mkdir -p "$reports"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$reports/ubsan"
export ASAN_OPTIONS="new_delete_type_mismatch=0:log_path=$reports/asan"
status=0
(cd "$asan" && ctest --output-on-failure -j"$jobs" --timeout 900 -L 'unit|integration' -LE 'soak|bench|release-only' "$@") ||
  status=$?
if [ -n "$(ls -A "$reports")" ]; then
  echo "test.sh: sanitizer reports:" >&2
  for f in "$reports"/*; do echo "== $f" >&2; head -n 60 "$f" >&2; done
  status=1
fi
[ "$status" -eq 0 ] || { echo "test.sh: the sanitizer stage failed" >&2; exit "$status"; }
echo "test.sh: sanitizer stage (unit + integration, ASan + UBSan) passed in $(($(date +%s) - begin)) s"

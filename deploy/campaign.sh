#!/usr/bin/env bash
# Campaigns: many runs of one base scenario, as a grid, random draws or a Latin hypercube.
#   deploy/campaign.sh CAMPAIGN.yaml [--out DIR] [--engine local|slurm] [--concurrency N]
#                      [--domain N] [--sbatch-args 'ARGS']
#   deploy/campaign.sh --resume DIR [--retry-failed] [--engine local|slurm] [--concurrency N] ...
# Installs what is missing (setup.sh), builds if the programs are not there, then runs
# deploy/campaign/runner.py with Debian's Python (PyYAML, numpy, h5py, matplotlib).
# GYROCOSIM_BIN_DIR=dir uses the programs there and skips the build. README.md, "Campaigns".
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/.." && pwd)"

"$here/setup.sh" >&2
if [ -z "${GYROCOSIM_BIN_DIR:-}" ]; then
  build="$repo/build"
  if [ ! -x "$build/bin/gyro-sim" ] || [ ! -x "$build/bin/gyro-logger" ]; then
    echo "campaign.sh: building in $build (log: $build/campaign-build.log)" >&2
    mkdir -p "$build"
    if ! { [ -f "$build/CMakeCache.txt" ] || cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release; } \
           > "$build/campaign-build.log" 2>&1 ||
       ! cmake --build "$build" -j2 >> "$build/campaign-build.log" 2>&1; then
      tail -n 30 "$build/campaign-build.log" >&2
      echo "campaign.sh: the build failed (see $build/campaign-build.log)" >&2
      exit 1
    fi
  fi
  export GYROCOSIM_BIN_DIR="$build/bin"
fi
exec /usr/bin/python3 "$here/campaign/runner.py" "$@"

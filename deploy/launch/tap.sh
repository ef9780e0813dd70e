#!/usr/bin/env bash
# Starts an observer of runs, gyro-tap (it reads, never writes, and no member waits for it):
#   deploy/launch/tap.sh [--domain N] [--run-id ID] [--every N] [--csv] [--topic status] [--duration S]
#       [--dds-profile NAME|FILE] [--discovery-server IP:PORT] [--security-dir DIR]   (deploy/launch/common.sh)
# With --run-id it watches that run (members, step, simulated time, real-time factor,
# alpha..delta) until its logger says FINISHED; without, it lists the runs on the domain.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
gyrocosim_launch tap "$@"

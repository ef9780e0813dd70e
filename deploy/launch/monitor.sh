#!/usr/bin/env bash
# Starts gyro-monitor, a web page of runs (an observer: it reads, never writes, and no member
# waits for it; its web server only answers GET and HEAD):
#   deploy/launch/monitor.sh [--domain N] [--run-id ID] [--listen HOST:PORT] [--scenario FILE] [--duration S]
#       [--dds-profile NAME|FILE] [--discovery-server IP:PORT] [--security-dir DIR]   (deploy/launch/common.sh)
#   deploy/launch/monitor.sh --run DIR [--listen HOST:PORT]    a finished run directory
# It prints its address (default http://127.0.0.1:8080/); from another machine open it through
# an SSH tunnel (README, "Live monitor").
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
gyrocosim_launch monitor "$@"

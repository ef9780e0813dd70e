#!/usr/bin/env bash
# Starts one service of the co-simulation, the vehicle's motion and its instruments:
#   deploy/launch/trajectory.sh SCENARIO.yaml [--domain N] [--run-id ID] [--peer-timeout S] [--dds-profile NAME|FILE]
#       [--discovery-server IP:PORT] [--security-dir DIR]   (deploy/launch/common.sh)
#   deploy/launch/trajectory.sh SCENARIO.yaml --check   (validate the scenario file, start nothing)
# Start the four (trajectory, plant, correction, logger) in any order, on this host or
# others (GYROCOSIM_PROFILE=lan), with the same scenario file, domain and run id.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
gyrocosim_launch trajectory "$@"

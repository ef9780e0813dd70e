#!/usr/bin/env bash
# Starts the Fast DDS discovery server that the services of the discovery-server profile
# are clients of (the server only brokers discovery: data flows between the services).
#   deploy/launch/discovery-server.sh [--listen IP] [--port PORT] [--server-id N]
#                                     [--discovery-server IP:PORT[;IP:PORT...]]
# Defaults: server id 0; address and port from entry N of GYROCOSIM_DISCOVERY_SERVER (the
# list the services are given, "IP:PORT;IP:PORT..."), else 0.0.0.0 (every interface) and
# 11811. (No secure variant: Fast DDS 2.9 cannot secure a discovery server, see common.sh.)
# This is what `fastdds discovery -i N -l IP -p PORT -x PROFILE@FILE` runs (fastdds-tools),
# started directly: `fastdds discovery` is a Python wrapper that runs the server as its
# child and does not pass SIGTERM on, so stopping it (systemd, a test) would orphan the
# server. The server uses the participant profile "gyrocosim_discovery_server" of
# deploy/profiles/discovery-server.xml: UDPv4 only, no shared memory.
set -euo pipefail

usage() {
  echo "usage: $0 [--listen IP] [--port PORT] [--server-id N] [--discovery-server IP:PORT[;...]]" >&2
  exit 1
}

listen="" port="" id=0
while [ $# -gt 0 ]; do
  case "$1" in
    --discovery-server) [ $# -ge 2 ] || usage; GYROCOSIM_DISCOVERY_SERVER="$2"; shift 2 ;;
    --listen) [ $# -ge 2 ] || usage; listen="$2"; shift 2 ;;
    --port) [ $# -ge 2 ] || usage; port="$2"; shift 2 ;;
    --server-id) [ $# -ge 2 ] || usage; id="$2"; shift 2 ;;
    *) echo "launch/discovery-server.sh: unknown argument $1" >&2; usage ;;
  esac
done
[[ "$id" =~ ^[0-9]+$ ]] && [ "$id" -le 255 ] ||
  { echo "launch/discovery-server.sh: --server-id $id: expected 0..255" >&2; exit 1; }

# This server's entry of the clients' list, if there is one.
if [ -n "${GYROCOSIM_DISCOVERY_SERVER:-}" ]; then
  IFS=";" read -ra entries <<< "$GYROCOSIM_DISCOVERY_SERVER"
  if [ "$id" -lt "${#entries[@]}" ] && [ -n "${entries[$id]}" ]; then
    entry="${entries[$id]}"
    [ -n "$listen" ] || listen="${entry%%:*}"
    if [ -z "$port" ] && [ "$entry" != "${entry#*:}" ]; then port="${entry#*:}"; fi
  fi
fi
listen="${listen:-0.0.0.0}"
port="${port:-11811}"
[[ "$port" =~ ^[0-9]+$ ]] && [ "$port" -ge 1 ] && [ "$port" -le 65535 ] ||
  { echo "launch/discovery-server.sh: port $port: expected 1..65535" >&2; exit 1; }

# The profile goes to the tool as -x; the variables meant for the clients must not reach it
# (it would load the file twice, or try to be a client).
profile_file="$(cd "$(dirname "${BASH_SOURCE[0]}")/../profiles" && pwd)/discovery-server.xml"
[ -r "$profile_file" ] || { echo "launch/discovery-server.sh: $profile_file not found" >&2; exit 1; }
unset ROS_DISCOVERY_SERVER FASTRTPS_DEFAULT_PROFILES_FILE

tool="$(command -v fast-discovery-server || true)"
if [ -z "$tool" ]; then
  echo "launch/discovery-server.sh: fast-discovery-server not found (Debian: apt-get install fastdds-tools)" >&2
  exit 1
fi
exec "$tool" -i "$id" -l "$listen" -p "$port" -x "gyrocosim_discovery_server@$profile_file"

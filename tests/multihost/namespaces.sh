#!/usr/bin/env bash
# Five "hosts" on one machine: the discovery server and the four services each in its own
# network namespace, joined by veth pairs to a bridge in a sixth namespace (the "switch").
# Addresses 10.213.<domain>.1-5/24 exist only on those namespaces' own interfaces; no
# namespace has a route off that subnet and the switch has no link to the machine's own
# network, so nothing can leave. The services run the discovery-server profile (UDPv4
# unicast only, no multicast, no shared memory), started in a mixed order (two services
# before the server), and must write the same files as the single-process gyro-sim, bit
# for bit. While they run, the test checks that nobody joins a multicast group, binds the
# domain's multicast port or maps shared memory, and afterwards that the samples really
# crossed the veths. Skips (exit 77) only where network namespaces cannot be created.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

NS_PREFIX="gyrocosim$DOMAIN"
SUBNET="10.213.$DOMAIN"
HOSTS=(discovery-server trajectory plant correction logger)
declare -A ADDR=([discovery-server]=1 [trajectory]=2 [plant]=3 [correction]=4 [logger]=5)
SERVER="$SUBNET.1:11811"

skip() {
  echo "SKIP: $*" >&2
  trap - EXIT
  exit 77
}

our_namespaces() { ip netns list 2>/dev/null | awk '{print $1}' | grep -x "$NS_PREFIX-[a-z-]*" || true; }

# Stops every process still inside our namespaces, then deletes them (veths and bridge go
# with them). Fails if one stays.
netns_teardown() {
  local ns p
  for ns in $(our_namespaces); do
    for p in $(ip netns pids "$ns" 2>/dev/null); do kill -KILL "$p" 2>/dev/null || true; done
    ip netns del "$ns" 2>/dev/null || true
  done
  if [ -n "$(our_namespaces)" ]; then
    echo "FAIL: network namespaces left behind: $(our_namespaces | tr '\n' ' ')" >&2
    return 1
  fi
}

if [ "$(id -u)" -ne 0 ]; then skip "network namespaces need root (ip netns add); this test runs as $(id -un)"; fi
command -v ip > /dev/null || skip "the ip tool (iproute2) is not installed: deploy/setup.sh installs it"
if [ -n "$(our_namespaces)" ]; then
  echo "removing namespaces of an earlier run of this test: $(our_namespaces | tr '\n' ' ')"
  netns_teardown
fi
CLEANUP+=(netns_teardown)
# The capability probe, on its own: a namespace with a bridge, and a veth pair into a second
# one. Only its failure skips; any later error of the set-up fails the test.
probe="$NS_PREFIX-probe"
if ! err="$(ip netns add "$probe" 2>&1)"; then
  skip "this machine cannot create network namespaces (ip netns add: $err)"
fi
if ! err="$(ip -n "$probe" link add br0 type bridge 2>&1)"; then
  skip "this machine cannot create a bridge in a network namespace (ip link add type bridge: $err)"
fi
if ! err="$(ip netns add "$probe-peer" 2>&1 && ip -n "$probe" link add p0 type veth peer name eth0 netns "$probe-peer" 2>&1)"; then
  skip "this machine cannot create veth pairs between network namespaces (ip link add type veth: $err)"
fi
netns_teardown

run() { "$@" || fail "network set-up: $* failed"; }
run ip netns add "$NS_PREFIX-switch"
run ip -n "$NS_PREFIX-switch" link add br0 type bridge
run ip -n "$NS_PREFIX-switch" link set br0 up
for h in "${HOSTS[@]}"; do
  ns="$NS_PREFIX-$h"
  port="port${ADDR[$h]}"  # interface names have at most 15 characters
  run ip netns add "$ns"
  run ip -n "$NS_PREFIX-switch" link add "$port" type veth peer name eth0 netns "$ns"
  run ip -n "$NS_PREFIX-switch" link set "$port" master br0 up
  run ip -n "$ns" link set lo up
  run ip -n "$ns" addr add "$SUBNET.${ADDR[$h]}/24" dev eth0
  run ip -n "$ns" link set eth0 up
done
# Isolation, checked rather than assumed: no default route anywhere, no address on the
# switch, and none of our interfaces in the machine's own namespace.
for ns in $(our_namespaces); do
  [ -z "$(ip -n "$ns" route show default)" ] || fail "$ns has a default route"
done
[ -z "$(ip -n "$NS_PREFIX-switch" -4 addr show)" ] || fail "the switch namespace has an IPv4 address"
! ip -o link show | grep -q ": port[1-5][@:]" || fail "a veth of the test is in the machine's own namespace"
echo "network: ${HOSTS[*]} on $SUBNET.0/24 (namespaces $NS_PREFIX-*), discovery server $SERVER"

reference "$WORK/reference"
run_id="$(new_run_id)"
out="$WORK/namespaces"
mkdir -p "$out/logs"

# in_host HOST NAME COMMAND...: COMMAND inside HOST's namespace (ip netns exec execs it, so
# the pid is the program's own once the launch script has exec'ed).
in_host() {
  local host="$1" name="$2"
  shift 2
  start "$name" "$out/logs/$name.log" ip netns exec "$NS_PREFIX-$host" "$@"
}
# service NAME options|env: one service in its namespace through its launch script, given
# the profile and the server's address as launch options or in the environment (both ways
# are what users do, so both are exercised).
service() {
  local s="$1" how="$2" extra=() setup=()
  [ "$s" = logger ] && extra=(--out "$out")
  if [ "$how" = options ]; then
    in_host "$s" "$s" "$LAUNCH/$s.sh" --dds-profile discovery-server --discovery-server "$SERVER" \
      "$SCENARIO" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  else
    in_host "$s" "$s" env GYROCOSIM_PROFILE=discovery-server GYROCOSIM_DISCOVERY_SERVER="$SERVER" \
      "$LAUNCH/$s.sh" "$SCENARIO" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  fi
}

# While the services run: no multicast group joined (only the all-hosts group 224.0.0.1,
# 010000E0 in /proc/net/igmp, which every interface has), no socket on the domain's
# multicast discovery port, no shared-memory segment mapped. /proc/PID/net is the view of
# (igmp: a group line has 4 fields, the group first)
# that process's own network namespace.
VIOLATIONS="$WORK/violations"
: > "$VIOLATIONS"
MCAST_PORT="$(printf '%04X' $((7400 + 250 * DOMAIN)))"
tick=0
check_isolation() {
  tick=$((tick + 1))
  [ $((tick % 3)) -eq 0 ] || return 0
  local s p
  for s in trajectory plant correction logger discovery-server; do
    p="${PID[$s]}"
    exited "$p" && continue
    awk -v s="$s" 'NF == 4 && $1 != "010000E0" {print s ": joined multicast group " $1}' \
      "/proc/$p/net/igmp" 2>/dev/null >> "$VIOLATIONS" || true
    awk -v s="$s" -v port=":$MCAST_PORT" 'index($2, port) == length($2) - 4 {print s ": bound the multicast port " $2}' \
      "/proc/$p/net/udp" 2>/dev/null >> "$VIOLATIONS" || true
    grep -q ' /dev/shm/' "/proc/$p/maps" 2>/dev/null && echo "$s: maps shared memory" >> "$VIOLATIONS"
  done
  return 0
}

# Start-up in a mixed order: two services before the server exists, two after.
service plant options
service logger env
sleep 1
in_host discovery-server discovery-server "$LAUNCH/discovery-server.sh" --discovery-server "$SERVER"
sleep 0.5
service correction env
service trajectory options
SAMPLE=check_isolation
wait_for 240 trajectory plant correction logger
SAMPLE=""
for s in trajectory plant correction logger; do
  if [ "${CODE[$s]}" -ne 0 ]; then
    tail -n 20 "$out"/logs/*.log >&2
    fail "$s exited with ${CODE[$s]} across namespaces"
  fi
done
exited "${PID[discovery-server]}" && fail "the discovery server died: $(cat "$out/logs/discovery-server.log")"
kill -TERM "${PID[discovery-server]}"
wait_for 10 discovery-server
grep -q "Server is running" "$out/logs/discovery-server.log" || fail "the discovery server did not start"

[ "$tick" -ge 6 ] || fail "the isolation checks ran only $tick times"
[ ! -s "$VIOLATIONS" ] || fail "not unicast UDP only: $(sort -u "$VIOLATIONS" | tr '\n' ';')"
same_tables "$WORK/reference" "$out"
completed "$out"

# The samples crossed the veths: each writing service sent at least one datagram per step.
steps="$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$out/summary.json")"
for h in "${HOSTS[@]}"; do
  tx="$(ip netns exec "$NS_PREFIX-$h" cat /sys/class/net/eth0/statistics/tx_packets)"
  echo "$h ($SUBNET.${ADDR[$h]}): $tx packets sent"
  case "$h" in
    trajectory|plant|correction) [ "$tx" -ge "$steps" ] || fail "$h sent $tx packets for $steps steps" ;;
    *) [ "$tx" -ge 1 ] || fail "$h sent nothing" ;;
  esac
done
echo "across namespaces (discovery server, UDP unicast): files identical to gyro-sim;" \
     "step time $(step_time "$out") ms (wall_s / steps)"

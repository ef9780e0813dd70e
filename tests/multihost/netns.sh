# Sourced after lib.sh by tests/multihost/namespaces.sh and step_times.sh: five "hosts" on
# one machine. The discovery server and the four services each get a network namespace
# (gyrocosim<domain>-<host>) with one veth into a bridge in a sixth namespace, the
# "switch"; addresses 10.213.<domain>.1-5/24 exist only on those namespaces' own
# interfaces. No namespace has a route off that subnet and the switch has no link to the
# machine's own network, so nothing can leave (checked by netns_setup, not assumed).
# netns_setup skips the test (exit 77) only where the machine cannot create namespaces,
# bridges or veth pairs; CLEANUP removes everything, also after a failure.

NS_PREFIX="gyrocosim$DOMAIN"
SUBNET="10.213.$DOMAIN"
HOSTS=(discovery-server trajectory plant correction logger)
declare -A ADDR=([discovery-server]=1 [trajectory]=2 [plant]=3 [correction]=4 [logger]=5)
SERVER="$SUBNET.1:11811"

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

skip() {
  echo "SKIP: $*" >&2
  netns_teardown > /dev/null 2>&1 || true
  trap - EXIT
  exit 77
}

netns_setup() {
  local err h ns port
  [ "$(id -u)" -eq 0 ] || skip "network namespaces need root (ip netns add); this runs as $(id -un)"
  command -v ip > /dev/null || skip "the ip tool (iproute2) is not installed: deploy/setup.sh installs it"
  if [ -n "$(our_namespaces)" ]; then
    echo "removing namespaces of an earlier run: $(our_namespaces | tr '\n' ' ')"
    netns_teardown
  fi
  CLEANUP+=(netns_teardown)
  # The capability probe, on its own: a namespace with a bridge, and a veth pair into a
  # second one. Only its failure skips; any later error of the set-up fails.
  err="$(ip netns add "$NS_PREFIX-probe" 2>&1)" ||
    skip "this machine cannot create network namespaces (ip netns add: $err)"
  err="$(ip -n "$NS_PREFIX-probe" link add br0 type bridge 2>&1)" ||
    skip "this machine cannot create a bridge in a network namespace (ip link add type bridge: $err)"
  err="$(ip netns add "$NS_PREFIX-probe-peer" 2>&1 &&
         ip -n "$NS_PREFIX-probe" link add p0 type veth peer name eth0 netns "$NS_PREFIX-probe-peer" 2>&1)" ||
    skip "this machine cannot create veth pairs between network namespaces (ip link add type veth: $err)"
  netns_teardown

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
}

run() { "$@" || fail "network set-up: $* failed"; }

# in_host OUT HOST NAME COMMAND...: COMMAND inside HOST's namespace, its log in OUT/logs
# (ip netns exec execs it, so the pid is the program's own once the launch script exec'ed).
in_host() {
  local out="$1" host="$2" name="$3"
  shift 3
  start "$name" "$out/logs/$name.log" ip netns exec "$NS_PREFIX-$host" "$@"
}

# service OUT RUN_ID NAME options|env: one service in its namespace through its launch
# script, given the profile and the server's address as launch options or in the
# environment (users do both, so both are exercised).
service() {
  local out="$1" run_id="$2" s="$3" how="$4" extra=()
  [ "$s" = logger ] && extra=(--out "$out")
  if [ "$how" = options ]; then
    in_host "$out" "$s" "$s" "$LAUNCH/$s.sh" --dds-profile discovery-server --discovery-server "$SERVER" \
      "$SCENARIO" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  else
    in_host "$out" "$s" "$s" env GYROCOSIM_PROFILE=discovery-server GYROCOSIM_DISCOVERY_SERVER="$SERVER" \
      "$LAUNCH/$s.sh" "$SCENARIO" --domain "$DOMAIN" --run-id "$run_id" "${extra[@]}"
  fi
}

# netns_run OUT: one co-simulation across the namespaces into OUT, started in a mixed order
# (two services before the server exists, two after); SAMPLE (lib.sh) runs while it does.
# Fails unless every service exits 0 and the server ran throughout; stops the server.
netns_run() {
  local out="$1" run_id s
  run_id="$(new_run_id)"
  mkdir -p "$out/logs"
  service "$out" "$run_id" plant options
  service "$out" "$run_id" logger env
  sleep 1
  in_host "$out" discovery-server discovery-server "$LAUNCH/discovery-server.sh" --discovery-server "$SERVER"
  sleep 0.5
  service "$out" "$run_id" correction env
  service "$out" "$run_id" trajectory options
  wait_for 240 trajectory plant correction logger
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
}

#!/usr/bin/env bash
# Five "hosts" on one machine (netns.sh): the discovery server and the four services each in
# its own network namespace, on a private subnet that exists only there. The services run
# the discovery-server profile (UDPv4 unicast only, no multicast, no shared memory),
# started in a mixed order (two before the server), and must write the same files as the
# single-process gyro-sim, bit for bit. While they run, the test checks that nobody joins a
# multicast group, binds the domain's multicast port or maps shared memory; afterwards,
# that the samples really crossed the veths. Skips (exit 77) only where network namespaces
# cannot be created.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
source "$(dirname "${BASH_SOURCE[0]}")/netns.sh"
netns_setup
reference "$WORK/reference"

# While the services run: no multicast group joined (only the all-hosts group 224.0.0.1,
# "010000E0" in /proc/net/igmp, which every interface is in; a group line has 4 fields),
# no socket on the domain's multicast discovery port 7400 + 250 * domain, no shared-memory
# segment mapped. /proc/PID/net shows that process's own network namespace.
VIOLATIONS="$WORK/violations"
: > "$VIOLATIONS"
MCAST_PORT="$(printf '%04X' $((7400 + 250 * DOMAIN)))"
declare -A CHECKS=()
check_isolation() {
  local s p
  for s in trajectory plant correction logger discovery-server; do
    p="${PID[$s]:-}"
    [ -n "$p" ] && ! exited "$p" || continue
    CHECKS[$s]=$((${CHECKS[$s]:-0} + 1))
    awk -v s="$s" 'NF == 4 && $1 != "010000E0" {print s ": joined multicast group " $1}' \
      "/proc/$p/net/igmp" 2>/dev/null >> "$VIOLATIONS" || true
    awk -v s="$s" -v port=":$MCAST_PORT" 'index($2, port) == length($2) - 4 {print s ": bound the multicast port " $2}' \
      "/proc/$p/net/udp" 2>/dev/null >> "$VIOLATIONS" || true
    if grep -q ' /dev/shm/' "/proc/$p/maps" 2>/dev/null; then echo "$s: maps shared memory" >> "$VIOLATIONS"; fi
  done
  return 0
}

out="$WORK/namespaces"
SAMPLE=check_isolation
netns_run "$out"
SAMPLE=""
for s in trajectory plant correction logger discovery-server; do
  [ "${CHECKS[$s]:-0}" -ge 2 ] || fail "the isolation checks saw $s running only ${CHECKS[$s]:-0} times"
done
echo "isolation checks: $(for s in "${!CHECKS[@]}"; do printf '%s %s times, ' "$s" "${CHECKS[$s]}"; done)none failed"
[ ! -s "$VIOLATIONS" ] || fail "not unicast UDP only: $(sort -u "$VIOLATIONS" | tr '\n' ';')"
same_tables "$WORK/reference" "$out"
completed "$out"

# The samples crossed the veths: the plant and the correction computer sent at least one
# datagram per step (measurements, torques), the trajectory at least one per batch of each
# of its two topics (32 steps per batch).
steps="$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$out/summary.json")"
batches=$(( (steps + 1 + 31) / 32 ))
for h in "${HOSTS[@]}"; do
  tx="$(ip netns exec "$NS_PREFIX-$h" cat /sys/class/net/eth0/statistics/tx_packets)"
  echo "$h ($SUBNET.${ADDR[$h]}): $tx packets sent"
  case "$h" in
    plant|correction) [ "$tx" -ge "$steps" ] || fail "$h sent $tx packets for $steps steps" ;;
    trajectory) [ "$tx" -ge $((2 * batches)) ] || fail "$h sent $tx packets for $batches batches of each topic" ;;
    *) [ "$tx" -ge 1 ] || fail "$h sent nothing" ;;
  esac
done
echo "across namespaces (discovery server, UDP unicast): files identical to gyro-sim;" \
     "step time $(step_time "$out") ms (wall_s / steps)"

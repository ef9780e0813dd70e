#!/usr/bin/env bash
# Determinism: two distributed runs give the same tables, bit for bit, and so do runs
# with the services started in other orders and with delays between them (logger last,
# plant first, ...), over the other transport profile, and slowed down by cosim.pace:
# the lockstep makes the result independent of timing.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

scenario="$SCENARIOS/flight_short.yaml"
distributed "$scenario" "$WORK/first" "logger plant correction trajectory"
distributed "$scenario" "$WORK/again" "logger plant correction trajectory"
same_tables "$WORK/first" "$WORK/again"
distributed "$scenario" "$WORK/plant-first" "plant trajectory:0.5 correction:1 logger:1.5"
same_tables "$WORK/first" "$WORK/plant-first"
distributed "$scenario" "$WORK/trajectory-first" "trajectory correction:1 logger:0.3 plant:1"
same_tables "$WORK/first" "$WORK/trajectory-first"

# The other profile (UDPv4 on every interface, for services on several hosts).
export GYROCOSIM_PROFILE=lan
distributed "$scenario" "$WORK/lan" "logger correction trajectory plant"
export GYROCOSIM_PROFILE=local
same_tables "$WORK/first" "$WORK/lan"

# Paced at 120 x real time (slower than the loop runs unpaced here: about 0.3 s), the
# 180 s take at least 1.5 s of wall time on the plant's clock, which paces the steps from
# the moment the plant sees all four services ready. summary.json's wall_s is the
# logger's, whose clock starts when the logger sees them ready, which can be a few
# milliseconds later (1.4989 s seen once in CI under load): hence the 20 ms.
sed 's/pace: fast/pace: 120/' "$scenario" > "$WORK/paced.yaml"
distributed "$WORK/paced.yaml" "$WORK/paced" "correction logger trajectory plant"
same_tables "$WORK/first" "$WORK/paced"
wall=$(sed -n 's/.*"wall_s": \([0-9.e+-]*\).*/\1/p' "$WORK/paced/summary.json")
awk -v w="$wall" 'BEGIN { exit !(w >= 1.48) }' ||
  fail "paced run took $wall s of wall time, expected >= 1.48 s (180 s at 120 x real time, less the" \
       "logger's later start)"
echo "six runs identical; the paced one took $wall s"

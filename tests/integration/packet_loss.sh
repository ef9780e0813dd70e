#!/usr/bin/env bash
# packet_loss.sh BIN DOMAIN WORK PERCENT: the four services over Fast DDS's lossy test
# transport (GYROCOSIM_TEST_DROP_PERCENT, UDPv4 on loopback, shared memory off), which
# drops PERCENT % of the datagrams carrying data or status samples: the run completes and
# its tables are bit-identical to a run over the same transport without loss and to
# gyro-sim. Each service must report that it really dropped datagrams.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
[ $# -eq 1 ] || fail "usage: packet_loss.sh BIN DOMAIN WORK PERCENT"
percent="$1"

scenario="$SCENARIOS/packet_loss.yaml"
"$BIN/gyro-sim" "$scenario" --out "$WORK/local" > "$WORK/local.log" 2>&1 || fail "gyro-sim: $(cat "$WORK/local.log")"
for p in 0 "$percent"; do
  export GYROCOSIM_TEST_DROP_PERCENT="$p"
  begin=$(date +%s%N)
  distributed "$scenario" "$WORK/loss-$p" "logger plant correction trajectory"
  wall_ms=$((($(date +%s%N) - begin) / 1000000))
  unset GYROCOSIM_TEST_DROP_PERCENT
  for s in trajectory plant correction logger; do
    line="$(grep "TEST ONLY (GYROCOSIM_TEST_DROP_PERCENT): dropped" "$WORK/loss-$p/logs/$s.log")" ||
      fail "$s did not use the lossy transport: $(cat "$WORK/loss-$p/logs/$s.log")"
    echo "  $p %: $line"
    dropped="$(sed -n 's/.*: dropped \([0-9]*\) of \([0-9]*\) datagrams.*/\1/p' <<< "$line")"
    sent="$(sed -n 's/.*: dropped \([0-9]*\) of \([0-9]*\) datagrams.*/\2/p' <<< "$line")"
    # The shim drops exactly every (100 / p)-th datagram with samples.
    [ "$dropped" -eq $((sent * p / 100)) ] || fail "$s dropped $dropped of $sent datagrams, expected $p %"
    [ "$p" -eq 0 ] || [ "$dropped" -gt 0 ] || fail "$s dropped nothing"
  done
  same_tables "$WORK/local" "$WORK/loss-$p"
  echo "$p % loss: run completed in $wall_ms ms, tables identical to gyro-sim"
done
same_tables "$WORK/loss-0" "$WORK/loss-$percent"
echo "with $percent % of the datagrams dropped: bit-identical to the run without loss"

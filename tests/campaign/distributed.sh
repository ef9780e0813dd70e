#!/usr/bin/env bash
# A distributed campaign (each point the four services through deploy/run.sh, all on this
# test's one domain, each run in the partition of its own run id), at concurrency 2 and
# then 1: every point completes; at concurrency 2 two runs overlapped in time; each run had
# a run id of its own; every point's four CSV files are equal across the two campaigns and
# equal gyro-sim's run of the point's scenario, byte for byte (the Slurm test compares its
# points with gyro-sim too: so all three agree).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
two_domains

file="$WORK/dist.yaml"
write_campaign "$file" distributed "  vehicle.instruments.speed_bias: {values: [-0.5, 0.5]}"
for c in 2 1; do
  campaign "$file" --out "$WORK/c$c" --concurrency "$c" --domain "$DOMAIN" > "$WORK/c$c.log" 2>&1 ||
    fail "concurrency $c: $(cat "$WORK/c$c.log")"
  [ "$(statuses "$WORK/c$c")" = "completed completed" ] || fail "concurrency $c: $(statuses "$WORK/c$c")"
  ids="$(grep -ho 'run id [0-9]*' "$WORK/c$c"/points/*/logs/point.log | sort -u | wc -l)"
  [ "$ids" -eq 2 ] || fail "concurrency $c: $ids distinct run ids in 2 points"
done
"$PY" - "$WORK/c2" <<'PY' || fail "at concurrency 2 no two points ran at once"
import datetime, json, glob, sys
spans = []
for f in sorted(glob.glob(sys.argv[1] + "/points/*/point.json")):
    r = json.load(open(f))
    t0 = datetime.datetime.strptime(r["started_utc"], "%Y-%m-%dT%H:%M:%S.%fZ").timestamp()
    spans.append((t0, t0 + r["wall_s"]))
overlap = any(a[0] < b[1] and b[0] < a[1] for i, a in enumerate(spans) for b in spans[i + 1:])
print("points overlapping in time at concurrency 2:", overlap)
sys.exit(0 if overlap else 1)
PY
for p in "$WORK"/c1/points/*/; do
  same_tables "$p" "$WORK/c2/points/$(basename "$p")"
done
echo "concurrency 1 and 2: every point's tables equal"
same_as_gyro_sim "$WORK/c2"

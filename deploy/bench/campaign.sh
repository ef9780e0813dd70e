#!/usr/bin/env bash
# Campaign throughput: deploy/campaigns/speed-log-bias.yaml (40 three-hour voyages, 108,000
# steps each) in local mode (gyro-sim) and distributed mode (four services per point), each
# at concurrency 1 and 2; prints one JSON object:
#   points_per_hour / steps_per_s / wall_s per mode and concurrency, the campaign's steps,
#   runner_overhead_per_point_s (at concurrency 1: the campaign's wall time less the points'
#   own runs - gyro-sim's or deploy/run.sh's wall time, from point.json - per point: validation,
#   point.py's start and record, metrics, aggregation, plots), and its ratio to the median
#   distributed point (the issue's bound: under 10 %).
#   deploy/bench/campaign.sh [--quick] [--mode local|distributed] [--domain N] [--out DIR]
# --quick: 4 points of 300 s (3000 steps), about a minute. Default DIR build/bench/campaign.
# The programs: GYROCOSIM_BIN_DIR or build/bin (build first).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
quick=0 domain=0 modes="local distributed" out="$repo/build/bench/campaign"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1; shift ;;
    --domain) domain="$2"; shift 2 ;;
    --mode) modes="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) echo "usage: deploy/bench/campaign.sh [--quick] [--mode local|distributed] [--domain N] [--out DIR]" >&2; exit 1 ;;
  esac
done
export GYROCOSIM_BIN_DIR="${GYROCOSIM_BIN_DIR:-$repo/build/bin}"
[ -x "$GYROCOSIM_BIN_DIR/gyro-sim" ] || { echo "bench/campaign.sh: $GYROCOSIM_BIN_DIR/gyro-sim not found: build first" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"
exec /usr/bin/python3 - "$repo" "$out" "$quick" "$domain" $modes <<'PY'
import json, os, re, statistics, subprocess, sys, time
repo, out, quick, domain, modes = sys.argv[1], sys.argv[2], sys.argv[3] == "1", int(sys.argv[4]), sys.argv[5:]
source = os.path.join(repo, "deploy", "campaigns", "speed-log-bias.yaml")
text = open(source).read().replace("scenario: ship-voyage-3h.yaml",
                                   f"scenario: {os.path.join(repo, 'deploy', 'campaigns', 'ship-voyage-3h.yaml')}")
if quick:   # the same campaign, 4 points of 300 s (one leg)
    base = open(os.path.join(repo, "deploy", "campaigns", "ship-voyage-3h.yaml")).read()
    base = re.sub(r"  legs:\n(    - .*\n)+", "  legs:\n    - {duration: 300, speed: 10, course_deg: 0}\n", base)
    base = base.replace("duration: 10800", "duration: 300")
    open(os.path.join(out, "base.yaml"), "w").write(base)
    text = re.sub(r"scenario: .*", f"scenario: {out}/base.yaml", text, count=1)
    text = text.replace("[-0.5, -0.25, 0, 0.25, 0.5]", "[-0.5, 0.5]").replace("[0, 70, 8]", "[0, 60, 2]")
    text = re.sub(r"from: [0-9]+", "from: 100", text)
results = {"campaign": "speed-log-bias" + (" (quick: 4 points of 300 s)" if quick else ""), "cores": os.cpu_count()}
overhead, point_walls = {}, {}
for mode in modes:
    for c in (1, 2):
        f = os.path.join(out, f"{mode}.yaml")
        open(f, "w").write(text.replace("mode: distributed", f"mode: {mode}"))
        d = os.path.join(out, f"{mode}-c{c}")
        begin = time.monotonic()
        r = subprocess.run(["/usr/bin/python3", os.path.join(repo, "deploy", "campaign", "runner.py"), f, "--out", d,
                            "--concurrency", str(c), "--domain", str(domain)], capture_output=True, text=True)
        wall = time.monotonic() - begin
        if r.returncode != 0:
            sys.exit(f"bench/campaign.sh: {mode} at concurrency {c} failed:\n{r.stderr[-2000:]}")
        plan = json.load(open(os.path.join(d, "plan.json")))
        recs = [json.load(open(os.path.join(d, "points", p["id"], "point.json"))) for p in plan["points"]]
        if any(x["status"] != "completed" for x in recs):
            sys.exit(f"bench/campaign.sh: {mode} at concurrency {c}: not every point completed")
        steps = sum(json.load(open(os.path.join(d, "points", p["id"], "summary.json")))["steps"] for p in plan["points"])
        n = len(recs)
        results[f"{mode}_c{c}"] = {"wall_s": round(wall, 2), "points_per_hour": round(n / wall * 3600, 1),
                                   "steps_per_s": round(steps / wall), "point_wall_s_median": round(statistics.median(x["wall_s"] for x in recs), 3)}
        if c == 1:
            overhead[mode] = (wall - sum(x["wall_s"] for x in recs)) / n
            point_walls[mode] = statistics.median(x["wall_s"] for x in recs)
        results["points"], results["steps"] = n, steps
results["runner_overhead_per_point_s"] = {m: round(v, 3) for m, v in overhead.items()}
if "distributed" in point_walls:
    results["runner_overhead_ratio_distributed"] = round(max(overhead.values()) / point_walls["distributed"], 4)
results["load_average"] = os.getloadavg()[0]
print(json.dumps(results, indent=1))
PY

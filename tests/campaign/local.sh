#!/usr/bin/env bash
# A local campaign (gyro-sim points), 2 x 2 grid, two of whose points reach the gyrosphere's
# singularity: the campaign goes on and ends (exit 0) with those two failed and their reason
# recorded; campaign.csv has the issue's columns and each completed point's metrics equal its
# summary.json's and, for the file's own metrics, numpy's over its truth.csv; stats.json's
# figures equal numpy's over campaign.csv, in all and by value; campaign.h5 holds the same
# table; the plots are PNG files; every point's tables equal gyro-sim's on its scenario.
# --resume reruns nothing; --resume --retry-failed reruns the failed points only.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

file="$WORK/local-grid.yaml"
write_campaign "$file" local "  vehicle.instruments.speed_bias: {values: [-0.5, 0.5]}
  gyrosphere.initial.beta_deg: {values: [0, 89.9]}
metrics:
  rms_beta_late: {column: beta, reduce: rms, from: 10}
  max_abs_gamma: {column: gamma, reduce: max_abs, from: 5, to: 20}
  final_delta: {column: delta, reduce: final}
  mean_alpha: {column: alpha, reduce: mean}"
out="$WORK/c"
campaign "$file" --out "$out" --concurrency 2 > "$WORK/run.log" 2>&1 || fail "the campaign failed: $(cat "$WORK/run.log")"
cat "$WORK/run.log"
[ "$(statuses "$out")" = "completed failed completed failed" ] || fail "statuses: $(statuses "$out")"
grep -q "point 0001: failed: exit 1: .*gyrosphere singular: |cos(beta)|" "$WORK/run.log" || fail "the failure's reason is not printed"

"$PY" - "$REPO" "$out" <<'PY' || fail "campaign.csv, stats.json, campaign.h5 or the plots (above)"
import csv, json, os, sys
import h5py, numpy as np
repo, out = sys.argv[1:]
sys.path.insert(0, os.path.join(repo, "deploy", "analysis"))
import gyro_results as gr
rows = list(csv.DictReader(open(os.path.join(out, "campaign.csv"))))
builtin = ["max_abs_alpha_deg", "final_alpha_deg", "t_1e_s", "t_1pct_settle_s"]
mine = ["rms_beta_late", "max_abs_gamma", "final_delta", "mean_alpha"]
header = open(os.path.join(out, "campaign.csv")).readline().strip().split(",")
assert header == ["point", "vehicle.instruments.speed_bias", "gyrosphere.initial.beta_deg", "status"] + builtin + mine + ["wall_s"], header
num = lambda s: None if s == "" else float(s)
for r in rows:
    d = os.path.join(out, "points", r["point"])
    rec = json.load(open(os.path.join(d, "point.json")))
    assert rec["status"] == r["status"]
    if r["status"] != "completed":
        assert "gyrosphere singular" in rec["reason"] and all(r[m] == "" for m in builtin + mine), (r, rec)
        continue
    s = json.load(open(os.path.join(d, "summary.json")))
    for m in builtin:
        assert num(r[m]) == s[m], (m, r[m], s[m])
    truth = gr.load_run(d, source="csv")["truth"]
    t = truth["t"]
    late = truth["beta"][t >= 10]
    assert num(r["rms_beta_late"]) == float(np.sqrt(np.mean(late * late))), r
    assert num(r["max_abs_gamma"]) == float(np.max(np.abs(truth["gamma"][(t >= 5) & (t <= 20)]))), r
    assert num(r["final_delta"]) == float(truth["delta"][-1]), r
    assert num(r["mean_alpha"]) == float(np.mean(truth["alpha"])), r
    assert float(r["wall_s"]) > 0
stats = json.load(open(os.path.join(out, "stats.json")))
assert stats["status"] == {"completed": 2, "failed": 2, "interrupted": 0, "pending": 0}, stats["status"]
assert [f["point"] for f in stats["failures"]] == ["0001", "0003"]
def check(group, s, m):
    x = np.array([num(r[m]) for r in group if r["status"] == "completed" and r[m] != ""])
    assert s["count"] == len(x), (m, s)
    if len(x) == 0:
        return
    p5, p50, p95 = np.percentile(x, [5, 50, 95])
    expect = {"mean": x.mean(), "min": x.min(), "max": x.max(), "p5": p5, "p50": p50, "p95": p95,
              "std": x.std(ddof=1) if len(x) > 1 else None}
    for k, v in expect.items():
        assert s[k] == (None if v is None else float(v)), (m, k, s[k], v)
for m in builtin + mine:
    check(rows, stats["metrics"][m], m)
    for value in ("-0.5", "0.5"):
        check([r for r in rows if r["vehicle.instruments.speed_bias"] == value],
              stats["by_parameter"]["vehicle.instruments.speed_bias"][value][m], m)
with h5py.File(os.path.join(out, "campaign.h5"), "r") as h5:
    assert sorted(h5.keys()) == sorted(header)
    for c in header:
        col = h5[c][()]
        for r, v in zip(rows, col):
            if isinstance(v, bytes):
                assert v.decode() == r[c], (c, v, r[c])
            else:
                assert (np.isnan(v) and r[c] == "") or v == float(r[c]), (c, v, r[c])
plots = sorted(p for p in os.listdir(os.path.join(out, "plots")) if not p.startswith("."))
assert "hist_rms_beta_late.png" in plots and "rms_beta_late_vs_vehicle.instruments.speed_bias.png" in plots, plots
for p in plots:
    assert open(os.path.join(out, "plots", p), "rb").read(8) == b"\x89PNG\r\n\x1a\n", p
print(f"campaign.csv, stats.json (all and by value), campaign.h5 and {len(plots)} plots as expected")
PY
same_as_gyro_sim "$out"

# Resume: nothing to rerun; then the failed points only (the completed ones untouched).
stamp() { stat -c %Y.%i "$out"/points/*/point.json | tr '\n' ' '; }
before="$(stamp)"
campaign --resume "$out" > "$WORK/resume.log" 2>&1 || fail "resume: $(cat "$WORK/resume.log")"
grep -q "2 completed (verified), 2 failed kept, 0 to run" "$WORK/resume.log" || fail "resume: $(cat "$WORK/resume.log")"
[ "$(stamp)" = "$before" ] || fail "resume without --retry-failed touched a point"
read -r -a b <<< "$before"
campaign --resume "$out" --retry-failed > "$WORK/retry.log" 2>&1 || fail "retry: $(cat "$WORK/retry.log")"
grep -q "2 completed (verified), 0 failed kept, 2 to run" "$WORK/retry.log" || fail "retry: $(cat "$WORK/retry.log")"
read -r -a a <<< "$(stamp)"
[ "${a[0]} ${a[2]}" = "${b[0]} ${b[2]}" ] || fail "--retry-failed reran a completed point"
[ "${a[1]}" != "${b[1]}" ] && [ "${a[3]}" != "${b[3]}" ] || fail "--retry-failed did not rerun the failed points"
[ "$(statuses "$out")" = "completed failed completed failed" ] || fail "after the retry: $(statuses "$out")"
echo "resume: nothing rerun; --retry-failed: the two failed points rerun, the completed kept"

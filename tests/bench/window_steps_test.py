#!/usr/bin/env python3
"""bench_report.py window-steps (deploy/bench/monitor.sh's figures) on made-up step times:
steps of 50 us in the none windows and 55 us in the page window give a ratio of 1.1; a
run that ends before the last window, a window without enough steps and windows out of
order are refused, each naming what is wrong."""
import json
import os
import subprocess
import sys
import tempfile

REPORT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bench_report.py")
S = 10**9
TICK = os.sysconf("SC_CLK_TCK")


def run(times, windows):
    with tempfile.TemporaryDirectory() as d:
        open(f"{d}/steps.txt", "w").write("".join(f"{t}\n" for t in times))
        json.dump(windows, open(f"{d}/windows.json", "w"))
        return subprocess.run([sys.executable, REPORT, "window-steps", f"{d}/steps.txt", f"{d}/windows.json", "1"],
                              capture_output=True, text=True)


def window(kind, begin_s, end_s, ticks, fps=None):
    w = {"kind": kind, "begin_ns": str(int(begin_s * S)), "end_ns": str(int(end_s * S)), "browser_ticks": ticks}
    if kind == "page":
        w["frames_per_s"] = fps
    return w


def step_times(end_s, page_from_s, page_to_s):
    times, t = [], 0
    while t < end_s * S:
        times.append(t)
        t += 55_000 if page_from_s * S <= t < page_to_s * S else 50_000
    return times


def expect_refusal(result, text):
    assert result.returncode == 1, (result.returncode, result.stdout, result.stderr)
    assert text in result.stderr, result.stderr


times = step_times(20, 6, 12)
windows = [window("none", 0, 6, 0), window("page", 6, 12, 6 * TICK // 10, 6.25), window("none", 12, 18, 0)]
r = run(times, windows)
assert r.returncode == 0, r.stderr
out = json.loads(r.stdout)
assert out["none_step_p50_us"] == 50.0 and out["page_step_p50_us"] == 55.0, out
assert out["ratios"] == [1.1] and out["page_over_none_ratio"] == 1.1, out
assert out["windows_p50_us"] == {"none": [50.0, 50.0], "page": [55.0]}, out
assert out["page_frames_per_s"] == 6.25 and out["browser_cpu_percent"] == {"none": 0.0, "page": 10.0}, out
# The first second of each window is left out: 5 s of steps each.
starts = lambda a, b: sum(1 for t in times if a * S <= t < b * S)
assert out["steps_timed"] == {"none": starts(1, 6) + starts(13, 18), "page": starts(7, 12)}, out["steps_timed"]

expect_refusal(run(step_times(17, 6, 12), windows), "the run ended before the last window did")
expect_refusal(run(times, [window("none", 0, 6, 0), window("page", 6, 6.5, 0, 6.25), window("none", 12, 18, 0)]),
               "window 1 (page) holds 0 steps (at least 1000 expected)")
expect_refusal(run(times, windows[:2]), "expected none, page, none, ..., none")
print("window-steps: ratio 1.1 from 50 and 55 us steps; a short run, an empty window and a bad order refused")

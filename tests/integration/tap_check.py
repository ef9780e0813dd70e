#!/usr/bin/env python3
"""Checks what `gyro-tap --run-id ID --csv` printed against the run's own tables.

  tap_check.py TAP.csv RUN_DIR [--min-rows N] [--every N] [--min-step K] [--finished] [--rtf R]

Every row with a step: the steps never go back and at least N distinct ones were shown
(all >= K; with --every, multiples of N but for the last report); t_s = t of that step in
truth.csv; alpha..delta [deg] equal truth.csv's [rad] at that step within the printed
precision (10 significant digits); the members' states are known ones and their steps
never go back. The last row shows all four members (--finished: the logger FINISHED at
the last step). --rtf-max R (a run paced at R x real time): every real-time factor is at most
1.25 R, and each one but the last report's is the simulated time advanced over the wall time since
the report before (the tap's definition; once-per-second reports).
Exits 1 naming the first row and field that is wrong."""
import argparse
import csv
import math
import statistics
import sys

ROLES = ["trajectory", "plant", "correction", "logger"]
STATES = {"STARTING", "READY", "RUNNING", "DONE", "FINISHED", "FAILED", "STOPPED"}


def fail(message):
    print(f"tap_check.py: {message}", file=sys.stderr)
    sys.exit(1)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("tap_csv")
    p.add_argument("run_dir")
    p.add_argument("--min-rows", type=int, default=1)
    p.add_argument("--every", type=int, default=0)
    p.add_argument("--min-step", type=int, default=0)
    p.add_argument("--finished", action="store_true")
    p.add_argument("--rtf-max", type=float)
    a = p.parse_args()

    truth = {}
    with open(f"{a.run_dir}/truth.csv") as f:
        for row in csv.DictReader(f):
            truth[int(row["step"])] = row
    last_step = max(truth)
    with open(a.tap_csv) as f:
        rows = list(csv.DictReader(f))
    header = ["wall_s", "run_id", "step", "t_s", "rtf", "alpha_deg", "beta_deg", "gamma_deg", "delta_deg"]
    for r in ROLES:
        header += [r, f"{r}_step"]
    if not rows and a.min_rows > 0:
        fail(f"{a.tap_csv}: no rows")
    if rows and list(rows[0].keys()) != header:
        fail(f"{a.tap_csv}: header {list(rows[0].keys())}, expected {header}")

    steps, rtfs = [], []
    member_step = {r: -1 for r in ROLES}
    previous = None  # the last row with a step
    for n, row in enumerate(rows, start=2):
        where = f"{a.tap_csv}:{n}"
        for r in ROLES:
            state, step = row[r], row[f"{r}_step"]
            if state == "":
                continue
            if state not in STATES:
                fail(f"{where}: {r} in state {state!r}")
            if int(step) < member_step[r]:
                fail(f"{where}: {r}'s step went back from {member_step[r]} to {step}")
            member_step[r] = int(step)
        if row["step"] == "":
            continue
        k = int(row["step"])
        if steps and k < steps[-1]:
            fail(f"{where}: step {k} after step {steps[-1]}")
        if k < a.min_step or k not in truth:
            fail(f"{where}: step {k} (expected {a.min_step} to {last_step})")
        if a.every and k % a.every != 0 and n != len(rows) + 1:
            fail(f"{where}: step {k} is not a multiple of --every {a.every}")
        ref = truth[k]
        if not math.isclose(float(row["t_s"]), float(ref["t"]), rel_tol=1e-9, abs_tol=1e-12):
            fail(f"{where}: t_s {row['t_s']} at step {k}, truth.csv has t = {ref['t']}")
        for angle in ["alpha", "beta", "gamma", "delta"]:
            shown = float(row[f"{angle}_deg"])
            want = math.degrees(float(ref[angle]))
            if not math.isclose(shown, want, rel_tol=1e-9, abs_tol=1e-15):
                fail(f"{where}: {angle}_deg {shown!r} at step {k}, truth.csv has {want!r} deg")
        if row["rtf"] != "" and a.rtf_max is not None:
            rtf = float(row["rtf"])
            if not 0 <= rtf <= 1.25 * a.rtf_max:
                fail(f"{where}: real-time factor {rtf} in a run paced at {a.rtf_max}")
            if previous is not None and n != len(rows) + 1:
                wall = float(row["wall_s"]) - float(previous["wall_s"])
                want = (float(row["t_s"]) - float(previous["t_s"])) / wall
                if not math.isclose(rtf, want, rel_tol=0.01, abs_tol=0.05):
                    fail(f"{where}: real-time factor {rtf}, but t advanced {float(row['t_s']) - float(previous['t_s'])} s "
                         f"in {wall} s since the report before ({want})")
            rtfs.append(rtf)
        steps.append(k)
        previous = row
    distinct = len(set(steps))
    if distinct < a.min_rows:
        fail(f"{a.tap_csv}: {distinct} distinct steps shown, expected at least {a.min_rows}")
    if rows:
        last = rows[-1]
        missing = [r for r in ROLES if last[r] == ""]
        if missing:
            fail(f"{a.tap_csv}: the last report does not show {missing}")
        if a.finished and (last["logger"] != "FINISHED" or last["step"] != str(last_step)):
            fail(f"{a.tap_csv}: the last report has the logger {last['logger']} at step {last['step']}, "
                 f"expected FINISHED at step {last_step}")
    if a.rtf_max is not None and not rtfs:
        fail(f"{a.tap_csv}: no real-time factor shown")
    print(f"{a.tap_csv}: {len(rows)} reports, {distinct} steps from {steps[0] if steps else '-'} to "
          f"{steps[-1] if steps else '-'}, each equal to truth.csv; median real-time factor "
          f"{statistics.median(rtfs) if rtfs else '-'}")


if __name__ == "__main__":
    main()

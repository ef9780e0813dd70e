#!/usr/bin/python3
"""compare_runs.py RUN_A RUN_B [--out PNG]

Overlays the true angles alpha, beta, gamma, delta [deg] of two run directories against time
(truth.csv or run.h5, whichever gyro_results.load_run reads) in PNG (default compare.png),
and prints, for each angle, the largest |A - B| [deg] and the step and time where it first
occurs (values printed with every digit, so they read back exactly). The runs must have the
same step dt and the same number of steps. Exit 0, or 1 with a message naming what is wrong.
Debian's /usr/bin/python3: python3-numpy, python3-h5py and python3-matplotlib (deploy/setup.sh).
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import gyro_results  # noqa: E402 (beside this script)

ANGLES = ("alpha", "beta", "gamma", "delta")


class Parser(argparse.ArgumentParser):
    def error(self, message):  # a usage error exits 1 like every other gyrocosim program
        self.print_usage(sys.stderr)
        sys.exit(f"compare_runs.py: {message}")


def largest_differences(a, b):
    """angle -> (max |A - B| in degrees, step, t) at its first occurrence."""
    result = {}
    for angle in ANGLES:
        difference = np.degrees(np.abs(a["truth"][angle] - b["truth"][angle]))
        step = int(np.argmax(difference))
        result[angle] = (float(difference[step]), step, float(a["truth"]["t"][step]))
    return result


def check_comparable(a, b):
    differs = []
    if a.dt_ns != b.dt_ns:
        differs.append(f"dt: {a.dt_ns} ns in {a.path}, {b.dt_ns} ns in {b.path}")
    if len(a["truth"]) != len(b["truth"]):
        differs.append(f"steps: {len(a['truth']) - 1} in {a.path}, {len(b['truth']) - 1} in {b.path}")
    if differs:
        raise gyro_results.RunFileError("the runs cannot be compared step by step: " + "; ".join(differs))


def plot(a, b, out):
    import matplotlib
    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(len(ANGLES), 1, sharex=True, figsize=(9, 8))
    for axis, angle in zip(axes, ANGLES):
        for run, style in ((a, "-"), (b, "--")):
            axis.plot(run["truth"]["t"], np.degrees(run["truth"][angle]), style, label=run.path)
        axis.set_ylabel(f"{angle} [deg]")
        axis.grid(True)
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main():
    parser = Parser(prog="compare_runs.py", description=__doc__.split("\n\n")[1])
    parser.add_argument("run_a", metavar="RUN_A")
    parser.add_argument("run_b", metavar="RUN_B")
    parser.add_argument("--out", metavar="PNG", default="compare.png")
    args = parser.parse_args()
    try:
        a, b = gyro_results.load_run(args.run_a), gyro_results.load_run(args.run_b)
        check_comparable(a, b)
    except gyro_results.RunFileError as e:
        sys.exit(f"compare_runs.py: {e}")
    print(f"A: {a.path} ({a.source}), B: {b.path} ({b.source}); {len(a['truth']) - 1} steps of {a.dt_ns} ns")
    for angle, (value, step, t) in largest_differences(a, b).items():
        print(f"{angle}: max |A - B| = {value!r} deg at step {step}, t = {t!r} s")
    try:
        plot(a, b, args.out)
    except OSError as e:
        sys.exit(f"compare_runs.py: {args.out}: cannot write the plot ({e.strerror or e})")
    print(f"plot: {args.out}")


if __name__ == "__main__":
    main()

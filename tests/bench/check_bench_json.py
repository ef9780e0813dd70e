#!/usr/bin/env python3
"""Checks that a bench.json written by deploy/bench.sh is complete: every key of the
issue is there and every figure is a finite number (the times themselves are not judged).
cosim_step_p50_us / _p99_us may be null only when bench.json says why (cosim_step_timing)."""
import json
import math
import os
import sys

NUMBERS = ["dds_rtt_p50_us", "dds_rtt_p99_us", "cosim_step_mean_us", "cosim_steps_per_s", "cosim_rtf",
           "local_steps_per_s", "plant_step_us", "law_call_ns", "logger_rows_per_s",
           "tap_step_p50_us", "notap_step_p50_us", "tap_overhead_ratio", "tap_cpu_percent",
           "h5_step_p50_us", "noh5_step_p50_us", "h5_overhead_ratio", "h5_logger_rows_per_cpu_s",
           "noh5_logger_rows_per_cpu_s", "h5_bytes_per_row"]
PER_STEP = ["cosim_step_p50_us", "cosim_step_p99_us", "cosim_step_p90_us", "cosim_step_p999_us", "cosim_step_max_us"]
PROCESSES = ["gyro-trajectory", "gyro-plant", "gyro-correction", "gyro-logger", "gyro-sim"]
MACHINE = ["cpu_model", "cores", "kernel", "date"]


def finite_positive(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value) and value > 0


def main(path):
    data = json.load(open(path))
    errors = []
    for key in NUMBERS:
        if not finite_positive(data.get(key)):
            errors.append(f"{key} = {data.get(key)!r}: expected a finite number > 0")
    for key in PER_STEP:
        if key not in data:
            errors.append(f"{key} missing")
        elif data[key] is None:
            if not str(data.get("cosim_step_timing", "")).startswith("unavailable"):
                errors.append(f"{key} is null but cosim_step_timing does not say why")
        elif not finite_positive(data[key]):
            errors.append(f"{key} = {data[key]!r}: expected a finite number > 0 or null")
    scaling = data.get("cosim_scaling")
    if not isinstance(scaling, list) or len(scaling) < 2:
        errors.append("cosim_scaling: expected the distributed runs of two or more lengths")
    else:
        for run in scaling:
            if not (finite_positive(run.get("us_per_step")) and isinstance(run.get("peak_rss_mb"), dict) and
                    all(finite_positive(run["peak_rss_mb"].get(p)) for p in PROCESSES[:4])):
                errors.append(f"cosim_scaling: incomplete run {run!r}")
    pairs = data.get("tap_pairs")
    if not isinstance(pairs, list) or not pairs or not all(
            finite_positive(p.get(k)) for p in pairs for k in ["tap_p50_us", "notap_p50_us"]):
        errors.append(f"tap_pairs = {pairs!r}: expected the alternated runs with and without a tap")
    pairs = data.get("h5_pairs")
    if not isinstance(pairs, list) or not pairs or not all(
            finite_positive(p.get(k)) for p in pairs
            for k in ["h5_p50_us", "noh5_p50_us", "h5_logger_rows_per_cpu_s", "noh5_logger_rows_per_cpu_s", "h5_file_bytes"]):
        errors.append(f"h5_pairs = {pairs!r}: expected the alternated runs with and without run.h5")
    png = data.get("cosim_step_histogram_png")
    if png is not None:  # null only with no step times (cosim_step_timing says why)
        png_path = os.path.join(os.path.dirname(os.path.abspath(path)), png)
        if not os.path.isfile(png_path) or open(png_path, "rb").read(8) != b"\x89PNG\r\n\x1a\n":
            errors.append(f"cosim_step_histogram_png = {png!r}: {png_path} is not a PNG")
    security = data.get("security")
    if not isinstance(security, dict) or not all(
            finite_positive(security.get(k)) for k in ["plain_step_us", "secure_step_us", "secure_over_plain"]):
        errors.append(f"security = {security!r}: expected plain_step_us, secure_step_us, secure_over_plain")
    for key in ["peak_rss_mb", "cpu_s"]:
        table = data.get(key)
        if not isinstance(table, dict):
            errors.append(f"{key}: expected a map per process")
            continue
        for p in PROCESSES:
            if not finite_positive(table.get(p)):
                errors.append(f"{key}[{p}] = {table.get(p)!r}: expected a finite number > 0")
    machine = data.get("machine", {})
    for key in MACHINE:
        if machine.get(key) in (None, ""):
            errors.append(f"machine.{key} missing")
    if data.get("cosim_equals_local") is not True:
        errors.append("cosim_equals_local is not true: the distributed run's files differ from gyro-sim's")
    if len(data.get("scaling", [])) != 3:
        errors.append("scaling: expected three gyro-sim runs")
    for e in errors:
        print(f"bench.json: {e}", file=sys.stderr)
    if errors:
        sys.exit(1)
    print(f"bench.json complete: {path}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: check_bench_json.py bench.json")
    main(sys.argv[1])

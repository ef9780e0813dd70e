#!/usr/bin/env python3
"""Checks the tables of a run directory after a fault (or not):

  verify_tables.py RUN_DIR REFERENCE_DIR [--status S] [--min-rows N] [--complete]

For truth.csv, measurements.csv, torques.csv and vehicle.csv: the header is the
reference's; every row is complete (the file ends with a newline, every row has the
header's number of fields, each field parses as a finite number); the steps are
consecutive from 0; and the file is a prefix of the reference run's file, byte for byte
(so every row present is the row gyro-sim wrote for that step).
--min-rows N: each table has at least N rows (the steps the logger reported recorded).
--complete: each table has exactly the reference's rows.
--common-prefix: the reference may also be the shorter one (a reference run that failed
too): the shorter file must be a prefix of the longer.
--torn NAME (repeatable): a table the program said it could not cut back to a complete row
(the file system refused): it may end in part of a row, still a prefix of the reference's.
--status S: summary.json exists with that status, its last_step is the last step of every
table, its rows their number of rows and its simulated_s their last t, and
samples_per_topic["records"] equals each table's number of rows (every record the logger
received is on disk: one record holds a step's row of each table).
"""
import argparse
import json
import math
import os
import sys

TABLES = {"truth.csv": "truth", "measurements.csv": "measurements", "torques.csv": "torques",
          "vehicle.csv": "vehicle"}


def check_table(path, reference_path, common_prefix=False, torn=False):
    """Returns the number of complete data rows; raises AssertionError naming the problem."""
    data = open(path, "rb").read()
    reference = open(reference_path, "rb").read()
    if torn:
        assert reference.startswith(data), f"{path}: it is not a prefix of {reference_path}"
        data = data[:data.rfind(b"\n") + 1]
    assert data.endswith(b"\n"), f"{path}: the last row is incomplete (no newline at the end)"
    lines = data.decode("ascii").split("\n")[:-1]
    header = reference.decode("ascii").split("\n", 1)[0]
    assert lines and lines[0] == header, f"{path}: header {lines[:1]} is not {header!r}"
    fields = header.count(",") + 1
    for number, line in enumerate(lines[1:]):
        parts = line.split(",")
        assert len(parts) == fields, f"{path}: row of step {number} has {len(parts)} fields, not {fields}: {line!r}"
        assert parts[0] == str(number), f"{path}: row {number + 1} has step {parts[0]}, expected {number}"
        for part in parts:
            value = float(part)  # raises on a torn or garbled number
            assert math.isfinite(value), f"{path}: step {number}: {part} is not finite"
    if common_prefix and len(reference) < len(data):
        assert data.startswith(reference), f"{path}: {reference_path} is not a prefix of it"
    else:
        assert reference.startswith(data), f"{path}: its {len(lines) - 1} rows are not a prefix of {reference_path}"
    return len(lines) - 1


def last_time(path):
    """t of the table's last row (0 with no row): the simulated time the run reached."""
    lines = open(path).read().split("\n")[1:-1]
    return float(lines[-1].split(",")[1]) if lines else 0.0


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("run_dir")
    parser.add_argument("reference_dir")
    parser.add_argument("--status")
    parser.add_argument("--min-rows", type=int, default=0)
    parser.add_argument("--complete", action="store_true")
    parser.add_argument("--common-prefix", action="store_true")
    parser.add_argument("--torn", action="append", default=[], choices=list(TABLES))
    args = parser.parse_args()
    rows = {}
    try:
        for name in TABLES:
            path = os.path.join(args.run_dir, name)
            assert os.path.exists(path), f"{path} is missing"
            rows[name] = check_table(path, os.path.join(args.reference_dir, name), args.common_prefix,
                                     name in args.torn)
            assert rows[name] >= args.min_rows, f"{path}: {rows[name]} rows, expected at least {args.min_rows}"
            if args.complete:
                expected = open(os.path.join(args.reference_dir, name), "rb").read().count(b"\n") - 1
                assert rows[name] == expected, f"{path}: {rows[name]} rows, expected all {expected}"
        if args.status:
            summary = json.load(open(os.path.join(args.run_dir, "summary.json")))
            assert summary["status"] == args.status, f"summary.json: status {summary['status']}, expected {args.status}"
            samples = summary["samples_per_topic"]
            for name in TABLES:
                assert samples["records"] == rows[name], \
                    f"{name}: {rows[name]} rows on disk but the logger received {samples['records']} records"
            assert summary["last_step"] == min(rows.values()) - 1, \
                f"summary.json: last_step {summary['last_step']}, but the tables end at {min(rows.values()) - 1}"
            assert summary["rows"] == min(rows.values()), \
                f"summary.json: rows {summary['rows']}, but the tables have {min(rows.values())}"
            last_t = last_time(os.path.join(args.run_dir, "truth.csv"))
            assert summary["simulated_s"] == last_t, \
                f"summary.json: simulated_s {summary['simulated_s']}, but the tables end at t = {last_t}"
    except (AssertionError, ValueError, OSError, KeyError) as e:
        print(f"verify_tables: {e}", file=sys.stderr)
        return 1
    print("tables valid (complete rows, consecutive steps, finite, a prefix of the reference): " +
          ", ".join(f"{name} {n} rows" for name, n in rows.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())

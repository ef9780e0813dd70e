#!/usr/bin/python3
"""Checks RUN_DIR/run.h5 against the run's CSV files and summary.json.

usage: h5_check.py RUN_DIR [--killed] [--status S]

Every table's datasets hold exactly the CSV's rows (with --killed: a prefix of them; a
killed writer's file is opened in SWMR mode, as its superblock still marks it open), each
value bit-equal to the CSV's number read with float() (the step with int()); the step is
int64, every other column float64, chunked, shuffle + gzip; each dataset has its units;
the root's attributes say what summary.json says (with --killed, whose logger wrote no
summary: the scenario text and status "running"). Prints each table's row counts.
"""
import argparse
import csv
import json
import os
import struct
import sys

import h5py
import numpy as np

UNITS = {"step": "1", "t": "s", "alpha": "rad", "beta": "rad", "gamma": "rad", "delta": "rad",
         "psi_plus_alpha": "rad", "m_zeta": "N m", "m_xstar": "N m", "m_z": "N m", "m_y1": "N m",
         "lat": "rad", "lon": "rad", "vn": "m/s", "ve": "m/s", "course": "rad", "speed": "m/s"}
TABLES = ["truth", "measurements", "torques", "vehicle"]


def fail(message):
    print(f"h5_check: {message}", file=sys.stderr)
    sys.exit(1)


def bits(x):
    return struct.pack("<d", x)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("run_dir")
    p.add_argument("--killed", action="store_true")
    p.add_argument("--status")
    a = p.parse_args()
    path = os.path.join(a.run_dir, "run.h5")
    with h5py.File(path, "r", swmr=a.killed) as f:
        if sorted(f.keys()) != sorted(TABLES):
            fail(f"{path}: groups {sorted(f.keys())}, expected {sorted(TABLES)}")
        for table in TABLES:
            with open(os.path.join(a.run_dir, table + ".csv"), newline="") as c:
                rows = list(csv.reader(c))
            header, rows = rows[0], rows[1:]
            group = f[table]
            if sorted(group.keys()) != sorted(header):
                fail(f"{path}/{table}: datasets {sorted(group.keys())}, CSV columns {header}")
            n = {len(group[col]) for col in header}
            if len(n) != 1:
                fail(f"{path}/{table}: columns of different lengths {n}")
            n = n.pop()
            if n > len(rows) or (not a.killed and n != len(rows)):
                fail(f"{path}/{table}: {n} rows, the CSV has {len(rows)}")
            for j, col in enumerate(header):
                d = group[col]
                want = np.dtype("int64") if col == "step" else np.dtype("float64")
                if d.dtype != want:
                    fail(f"{path}/{table}/{col}: dtype {d.dtype}, expected {want}")
                if d.attrs.get("units") != UNITS[col]:
                    fail(f"{path}/{table}/{col}: units {d.attrs.get('units')!r}, expected {UNITS[col]!r}")
                if d.chunks is None or d.compression != "gzip" or not d.shuffle:
                    fail(f"{path}/{table}/{col}: chunks {d.chunks}, compression {d.compression}, shuffle {d.shuffle}")
                values = d[:].tolist()
                for i in range(n):
                    if col == "step":
                        same = values[i] == int(rows[i][j])
                    else:
                        same = bits(values[i]) == bits(float(rows[i][j]))
                    if not same:
                        fail(f"{path}/{table}/{col}[{i}] = {values[i]!r}, the CSV has {rows[i][j]}")
            print(f"{table}: {n} rows in run.h5, {len(rows)} in {table}.csv")
        attrs = {k: f.attrs[k] for k in f.attrs}
    expected_keys = {"scenario_name", "configuration", "scenario", "program_version", "status", "error", "dt_ns"}
    if set(attrs) != expected_keys:
        fail(f"{path}: root attributes {sorted(attrs)}, expected {sorted(expected_keys)}")
    if a.killed:
        want = {"status": "running", "error": ""}
    else:
        with open(os.path.join(a.run_dir, "summary.json")) as s:
            summary = json.load(s)
        if json.loads(attrs["configuration"]) != summary["configuration"]:
            fail(f"{path}: configuration differs from summary.json's")
        want = {"scenario_name": summary["scenario"], "scenario": summary["scenario_yaml"],
                "program_version": summary["version"], "status": summary["status"],
                "error": summary["error"] or "", "dt_ns": summary["configuration"]["cosim"]["dt_ns"]}
    if a.status:
        want["status"] = a.status
    for k, v in want.items():
        if attrs[k] != v:
            fail(f"{path}: attribute {k} = {attrs[k]!r}, expected {v!r}")
    if not isinstance(attrs["dt_ns"], np.int64):
        fail(f"{path}: dt_ns is a {type(attrs['dt_ns'])}, expected int64")
    print(f"run.h5 attributes: status {attrs['status']!r}, error {attrs['error']!r}, dt_ns {attrs['dt_ns']}")


if __name__ == "__main__":
    main()

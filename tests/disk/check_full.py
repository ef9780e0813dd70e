#!/usr/bin/python3
"""What a run directory holds after its disk filled up (or not):

  check_full.py RUN_DIR REFERENCE_DIR STDERR_FILE

Prints one line: "<class> <rows>", the class being
  reserve    summary.json's space could not be reserved: no summary.json, no table
  failed     summary.json says failed, with the file and "No space left on device"
  completed  summary.json says completed, every table holds every row
and checks what the issue asks: every table ends at a complete row and is a prefix of
the reference's (verify_tables.py, run before this); all four end at the same step, that
of summary.json's last_step; run.h5 opens (h5py, SWMR), holds no row the CSVs do not and
those bit-equal to the reference's, or is gone and summary.json's error says it was removed; the program's first message names the file
and the error. Raises AssertionError naming what is wrong.
"""
import json
import os
import sys

run, reference, stderr_file = sys.argv[1:]
TABLES = ["truth", "measurements", "torques", "vehicle"]
ENOSPC = "No space left on device"
messages = [l for l in open(stderr_file).read().splitlines() if l.strip()]
first = messages[0] if messages else ""


def data_rows(table):
    path = os.path.join(run, table + ".csv")
    if not os.path.exists(path):
        return None
    data = open(path, "rb").read()
    assert data == b"" or data.endswith(b"\n"), f"{path} ends in a partial row: {data[-80:]!r}"
    lines = data.decode().splitlines()
    return lines[1:] if lines else []


summary_path = os.path.join(run, "summary.json")
if not os.path.exists(summary_path):
    assert "summary.json" in first and ENOSPC in first, f"no summary.json, and the first message is {first!r}"
    print("reserve 0")
    sys.exit(0)
summary = json.load(open(summary_path))
assert not os.path.exists(summary_path + ".tmp"), "summary.json.tmp left beside summary.json"
last = summary["last_step"]
for table in TABLES:
    rows = data_rows(table)
    got = len(rows) if rows else 0
    assert got == last + 1, f"{table}.csv has {got} rows, summary.json's last_step is {last}"
    if rows:
        assert int(rows[-1].split(",")[0]) == last, f"{table}.csv ends at step {rows[-1].split(',')[0]}, not {last}"
assert summary["rows"] == last + 1
if summary["status"] == "completed":
    assert last == summary["steps"], f"completed at last_step {last} of {summary['steps']}"
    print(f"completed {last + 1}")
else:
    assert summary["status"] == "failed", summary["status"]
    error = summary["error"] or ""
    assert ENOSPC in error and run in error, f"summary.json's error does not name the file and the error: {error!r}"
    file = error.split(":", 1)[0]
    assert file.startswith(run + "/"), f"the error names no file of the run first: {error!r}"
    assert file in first and ENOSPC in first, f"the first message is {first!r}, not about {file}"
    print(f"failed {last + 1}")

h5 = os.path.join(run, "run.h5")
if not os.path.exists(h5):  # removed after a failure of its own, or a CSV's header failed first
    assert summary["status"] == "failed" and ("run.h5 removed" in summary["error"] or last == -1), \
        f"no run.h5, and summary.json does not say it was removed: {summary['error']!r}"
elif summary["last_step"] >= 0:
    import h5py  # Debian's python3-h5py
    f = h5py.File(h5, "r", swmr=True)
    if True:
        ref = h5py.File(os.path.join(reference, "run.h5"), "r")
        for table in TABLES:
            n = f[table]["step"].shape[0]
            assert n <= last + 1, f"run.h5's {table} has {n} rows, the CSVs {last + 1}"
            for column in f[table]:
                a, b = f[table][column][:n], ref[table][column][:n]
                assert a.tobytes() == b.tobytes(), f"run.h5 {table}/{column} differs from the reference"
        status = f.attrs["status"]
        assert status in ("running", summary["status"]), f"run.h5's status {status!r}"

"""Reading gyrocosim's results in Python: a run directory and a directory of runs.

    import gyro_results as gr
    run = gr.load_run("runs/flight-short")      # reads run.h5 if present, else the CSVs
    run.source                                  # "hdf5" or "csv": which files were read
    alpha = run["truth"]["alpha"]               # numpy float64 array, one value per step
    run["truth"].units["alpha"]                 # "rad"
    run.summary["status"]                       # summary.json as a dict
    runs = gr.load_campaign("campaigns/k-sweep")   # one row per run directory in it

Both sources give the same arrays, bit for bit: the CSVs hold the shortest decimal that reads
back exactly, numpy reads it back exactly (the double float() reads), run.h5 holds the doubles. Anything
wrong with the files (a missing file, a torn row, a non-number or NaN, columns of different
lengths, steps not 0, 1, 2, ...) raises RunFileError naming the file and the problem: a value
that is not finite is never handed on.

Debian's python3-h5py and python3-numpy (deploy/setup.sh) live in /usr/bin/python3.
"""
import io
import json
import os
from dataclasses import dataclass

import numpy as np

TABLES = ("truth", "measurements", "torques", "vehicle")
HDF5_FILE = "run.h5"
SUMMARY_FILE = "summary.json"

# The CSVs carry no units; the README's run-directory contract does, and run.h5 carries the
# same strings as each dataset's `units` attribute (the analysis test checks they agree).
CSV_UNITS = {
    "step": "1", "t": "s",
    "alpha": "rad", "beta": "rad", "gamma": "rad", "delta": "rad", "psi_plus_alpha": "rad",
    "m_zeta": "N m", "m_xstar": "N m", "m_z": "N m", "m_y1": "N m",
    "lat": "rad", "lon": "rad", "vn": "m/s", "ve": "m/s", "course": "rad", "speed": "m/s",
}


class RunFileError(ValueError):
    """A result file is missing or not what gyrocosim writes; the message names the file."""


@dataclass(frozen=True)
class Table:
    """One table of a run: columns in the file's order (step int64, the others float64)."""
    name: str
    columns: dict  # column name -> 1-D numpy array
    units: dict    # column name -> unit string ("rad", "s", "m/s", "N m", "1")

    def __getitem__(self, column):
        return self.columns[column]

    def __len__(self):
        return len(self.columns["step"])


@dataclass(frozen=True)
class Run:
    """A run directory's four tables and its summary."""
    path: str
    source: str    # "hdf5" (run.h5 was read) or "csv"
    tables: dict   # "truth", "measurements", "torques", "vehicle" -> Table
    summary: dict  # summary.json

    def __getitem__(self, table):
        return self.tables[table]

    @property
    def dt_ns(self):
        """The communication step in integer nanoseconds (the resolved configuration's)."""
        return self.summary["configuration"]["cosim"]["dt_ns"]


def load_run(directory, source="auto"):
    """The run in `directory`. source: "auto" (run.h5 if present, else the CSVs), "hdf5" or "csv"."""
    if not os.path.isdir(directory):
        raise RunFileError(f"{directory}: no such run directory")
    h5_path = os.path.join(directory, HDF5_FILE)
    if source == "auto":
        source = "hdf5" if os.path.exists(h5_path) else "csv"
    if source == "hdf5":
        tables = _read_hdf5(h5_path)
    elif source == "csv":
        tables = {name: _read_csv(os.path.join(directory, name + ".csv"), name) for name in TABLES}
    else:
        raise ValueError(f"source {source!r}: allowed are 'auto', 'hdf5', 'csv'")
    return Run(directory, source, tables, _read_summary(os.path.join(directory, SUMMARY_FILE)))


def load_campaign(directory):
    """The summary figures of every run directory below `directory`, one row per run.

    Each subdirectory must be a run directory (with summary.json); they are read in name order.
    Returns a dict of columns: "run" (the subdirectory's name), then every scalar of summary.json
    named by its path ("status", "max_abs_alpha_deg", "configuration.correction.K", ...; lists
    are left out). A column of numbers is a numpy masked array, masked where a run has null
    or lacks the key (never NaN); any other column is a list with None there.
    Campaigns will write campaign.h5 (the campaign issue, not landed yet); this will read it then.
    """
    if not os.path.isdir(directory):
        raise RunFileError(f"{directory}: no such campaign directory")
    names = sorted(n for n in os.listdir(directory) if os.path.isdir(os.path.join(directory, n)))
    if not names:
        raise RunFileError(f"{directory}: no run directory in it")
    rows = [_flatten(_read_summary(os.path.join(directory, n, SUMMARY_FILE))) for n in names]
    keys = list(dict.fromkeys(k for row in rows for k in row))  # first-seen order
    table = {"run": names}
    for key in keys:
        values = [row.get(key) for row in rows]
        present = [v for v in values if v is not None]
        if present and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
            table[key] = np.ma.masked_array([np.nan if v is None else v for v in values],
                                            mask=[v is None for v in values], dtype=np.float64)
        else:
            table[key] = values
    return table


def _flatten(summary, prefix=""):
    flat = {}
    for key, value in summary.items():
        if isinstance(value, dict):
            flat.update(_flatten(value, prefix + key + "."))
        elif not isinstance(value, list):
            flat[prefix + key] = value
    return flat


def _read_summary(path):
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f, parse_constant=_no_constant(path))
    except FileNotFoundError:
        raise RunFileError(f"{path}: missing") from None
    except json.JSONDecodeError as e:
        raise RunFileError(f"{path}: not valid JSON ({e})") from None
    if not isinstance(summary, dict):
        raise RunFileError(f"{path}: not a JSON object")
    return summary


def _no_constant(path):
    def refuse(name):  # json accepts NaN and Infinity unless told not to
        raise RunFileError(f"{path}: {name} is not a finite number")
    return refuse


def _read_csv(path, name):
    try:
        with open(path, encoding="ascii") as f:
            text = f.read()
    except FileNotFoundError:
        raise RunFileError(f"{path}: missing") from None
    except UnicodeDecodeError as e:
        raise RunFileError(f"{path}: not ASCII text (byte {e.start})") from None
    if not text:
        raise RunFileError(f"{path}: empty (not even a header)")
    if not text.endswith("\n"):
        raise RunFileError(f"{path}: the last row is incomplete (no newline at the end)")
    header_line, body = text.split("\n", 1)
    header = header_line.split(",")
    if header[:2] != ["step", "t"]:
        raise RunFileError(f"{path}: the header is {header_line!r}, expected step,t first")
    units = {c: _csv_unit(path, c) for c in header}
    # numpy's C parser reads the same doubles as float() (the test checks it) at 5x its speed,
    # but skips blank lines (fewer rows than lines) and names no column: any doubt goes to the
    # slow scan that says what is wrong.
    values = np.empty((0, len(header)))
    if body:
        try:
            values = np.loadtxt(io.StringIO(body), delimiter=",", dtype=np.float64, ndmin=2, comments=None)
        except ValueError:
            raise _csv_problem(path, header, body) from None
    with np.errstate(invalid="ignore"):  # a NaN step: the scan below names it
        step = values[:, 0].astype(np.int64)
    if values.shape != (body.count("\n"), len(header)) or np.any(step != values[:, 0]):
        raise _csv_problem(path, header, body)
    columns = {c: (step if c == "step" else values[:, i].copy()) for i, c in enumerate(header)}
    return _checked(path, name, columns, units)


def _csv_problem(path, header, body):
    """The first wrong row or field of a table numpy would not read, as an error."""
    for number, line in enumerate(body.split("\n")[:-1]):
        fields = line.split(",")
        if len(fields) != len(header):
            return RunFileError(f"{path}: line {number + 2} has {len(fields)} field{'s' * (len(fields) != 1)}, "
                                 f"the header {len(header)}")
        for column, field in zip(header, fields):
            try:
                int(field) if column == "step" else float(field)
            except ValueError:
                kind = "an integer" if column == "step" else "a number"
                return RunFileError(f"{path}: line {number + 2}, column {column}: {field!r} is not {kind}")
    return RunFileError(f"{path}: not a table of numbers")


def _csv_unit(path, column):
    if column not in CSV_UNITS:
        raise RunFileError(f"{path}: unknown column {column!r} (no unit known for it)")
    return CSV_UNITS[column]


def _read_hdf5(path):
    import h5py  # only the HDF5 path needs it
    try:
        # SWMR: the file may still be being written (a run in progress) and is read as flushed.
        f = h5py.File(path, "r", swmr=True)
    except OSError as e:
        raise RunFileError(f"{path}: cannot be opened as HDF5 ({e})") from None
    with f:
        tables = {}
        for name in TABLES:
            if name not in f or not isinstance(f[name], h5py.Group):
                raise RunFileError(f"{path}: no group /{name}")
            columns, units = {}, {}
            for column, dataset in f[name].items():
                where = f"{path}: /{name}/{column}"
                if not isinstance(dataset, h5py.Dataset) or dataset.ndim != 1:
                    raise RunFileError(f"{where}: not a 1-D dataset")
                want = np.int64 if column == "step" else np.float64
                if dataset.dtype != want:
                    raise RunFileError(f"{where}: type {dataset.dtype}, expected {np.dtype(want)}")
                unit = dataset.attrs.get("units")
                if unit is None:
                    raise RunFileError(f"{where}: no units attribute")
                columns[column] = dataset[()]
                units[column] = unit.decode() if isinstance(unit, bytes) else str(unit)
            tables[name] = _checked(f"{path}: /{name}", name, _in_csv_order(columns), units)
    return tables


def _in_csv_order(columns):
    # HDF5 lists a group's members by name; the CSV order is step, t, then the contract's.
    order = list(CSV_UNITS)
    return dict(sorted(columns.items(), key=lambda kv: order.index(kv[0]) if kv[0] in order else len(order)))


def _checked(where, name, columns, units):
    """The table after the checks every source must pass."""
    if list(columns)[:2] != ["step", "t"]:
        raise RunFileError(f"{where}: the columns are {list(columns)}, expected step, t first")
    lengths = {column: len(values) for column, values in columns.items()}
    if len(set(lengths.values())) != 1:
        raise RunFileError(f"{where}: the columns have different lengths: {lengths}")
    step = columns["step"]
    wrong = np.flatnonzero(step != np.arange(len(step)))
    if wrong.size:
        raise RunFileError(f"{where}: row {wrong[0]} has step {step[wrong[0]]}, expected {wrong[0]}")
    for column, values in columns.items():
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise RunFileError(f"{where}: column {column} at step {bad[0]}: {values[bad[0]]} is not finite")
    return Table(name, columns, units)

"""deploy/analysis on real runs of gyro-sim:

  analysis_test.py SOURCE_DIR BIN_DIR WORK_DIR CASE

CASE: load_run_csv, load_run_hdf5, compare_runs, bad_input, bad_hdf5, load_campaign. Each case makes its runs in
WORK_DIR (emptied first) from tests/integration/scenarios/flight_short.yaml, varied; any
failed check raises, naming what differs.
"""
import json
import os
import shutil
import struct
import subprocess
import sys

import numpy as np

SOURCE, BIN, WORK, CASE = sys.argv[1:5]
ANALYSIS = os.path.join(SOURCE, "deploy", "analysis")
sys.path.insert(0, ANALYSIS)
import gyro_results  # noqa: E402

SCENARIO = os.path.join(SOURCE, "tests", "integration", "scenarios", "flight_short.yaml")
# The README's run-directory contract, written out here to check the module against it.
UNITS = {
    "truth": {"step": "1", "t": "s", "alpha": "rad", "beta": "rad", "gamma": "rad", "delta": "rad"},
    "measurements": {"step": "1", "t": "s", "beta": "rad", "gamma": "rad", "psi_plus_alpha": "rad"},
    "torques": {"step": "1", "t": "s", "m_zeta": "N m", "m_xstar": "N m", "m_z": "N m", "m_y1": "N m"},
    "vehicle": {"step": "1", "t": "s", "lat": "rad", "lon": "rad", "vn": "m/s", "ve": "m/s",
                "course": "rad", "speed": "m/s"},
}


def make_run(name, formats="csv", **replace):
    """A gyro-sim run in WORK/name of flight_short with text replacements (old=new, each must occur)."""
    text = open(SCENARIO).read()
    for old, new in replace.values():
        assert old in text, f"{old!r} is not in {SCENARIO}"
        text = text.replace(old, new)
    scenario = os.path.join(WORK, name + ".yaml")
    with open(scenario, "w") as f:
        f.write(text + f"output: {{formats: [{formats}]}}\n")
    out = os.path.join(WORK, name)
    subprocess.run([os.path.join(BIN, "gyro-sim"), scenario, "--out", out], check=True,
                   stdout=subprocess.DEVNULL)
    return out


def csv_text_columns(path):
    """header, and each column's fields as text, read without the module."""
    lines = open(path).read().split("\n")
    assert lines[-1] == "", f"{path}: no newline at the end"
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:-1]]
    return header, {c: [row[i] for row in rows] for i, c in enumerate(header)}


def bits(x):
    return struct.pack("<d", x)


def case_load_run_csv():
    run_dir = make_run("a")
    run = gyro_results.load_run(run_dir)
    assert run.source == "csv", f"source {run.source!r}, expected 'csv' (no run.h5 written)"
    assert not os.path.exists(os.path.join(run_dir, "run.h5"))
    assert run.summary == json.load(open(os.path.join(run_dir, "summary.json")))
    assert run.dt_ns == 100000000
    for name in gyro_results.TABLES:
        table = run[name]
        header, texts = csv_text_columns(os.path.join(run_dir, name + ".csv"))
        assert list(table.columns) == header, f"{name}: columns {list(table.columns)}, CSV {header}"
        assert table.units == UNITS[name], f"{name}: units {table.units}"
        assert len(table) == 1801, f"{name}: {len(table)} rows"
        assert table["step"].dtype == np.int64 and list(table["step"]) == [int(s) for s in texts["step"]]
        for column in header[1:]:
            values = table[column]
            assert values.dtype == np.float64, f"{name}.{column}: {values.dtype}"
            for step, text in enumerate(texts[column]):
                assert bits(values[step]) == bits(float(text)), \
                    f"{name}.{column} step {step}: {values[step]!r} is not the CSV's {text}"
    print(f"load_run(csv): {sum(len(run[n].columns) * len(run[n]) for n in run.tables)} values bit-equal to the CSV text")


def same_tables(a, b):
    """The tables of runs a and b hold the same columns, units and values, bit for bit."""
    for name in gyro_results.TABLES:
        ta, tb = a[name], b[name]
        assert list(ta.columns) == list(tb.columns), f"{name}: {list(ta.columns)} against {list(tb.columns)}"
        assert ta.units == tb.units == UNITS[name], f"{name}: units {ta.units} against {tb.units}"
        for column in ta.columns:
            x, y = ta[column], tb[column]
            assert x.dtype == y.dtype and x.tobytes() == y.tobytes(), \
                f"{name}.{column}: {a.source} of {a.path} and {b.source} of {b.path} differ"


def case_load_run_hdf5():
    both = make_run("both", "csv, hdf5")
    run = gyro_results.load_run(both)
    assert run.source == "hdf5", f"source {run.source!r} with run.h5 present"
    from_csv = gyro_results.load_run(both, source="csv")
    same_tables(run, from_csv)
    assert run.summary == from_csv.summary
    only = make_run("only", "hdf5")
    assert not os.path.exists(os.path.join(only, "truth.csv")), "formats: [hdf5] wrote truth.csv"
    same_tables(gyro_results.load_run(only), from_csv)
    try:
        gyro_results.load_run(only, source="csv")
        raise AssertionError("source='csv' read a run without CSVs")
    except gyro_results.RunFileError as e:
        assert str(e) == os.path.join(only, "truth.csv") + ": missing", str(e)
    same = compare(only, both, os.path.join(WORK, "only_both.png"))
    assert same.returncode == 0 and f"A: {only} (hdf5)" in same.stdout, same.stdout + same.stderr
    assert all(v == (0.0, 0, 0.0) for v in printed_differences(same.stdout).values()), same.stdout
    print(f"load_run(hdf5): the CSVs' {sum(len(run[n].columns) * len(run[n]) for n in run.tables)} values, "
          "bit for bit, with the contract's units")


def compare(a, b, png):
    return subprocess.run([sys.executable, os.path.join(ANALYSIS, "compare_runs.py"), a, b, "--out", png],
                          capture_output=True, text=True)


def printed_differences(stdout):
    """angle -> (value, step, t) from lines 'alpha: max |A - B| = V deg at step S, t = T s'."""
    result = {}
    for line in stdout.splitlines():
        if ": max |A - B| = " in line:
            angle, rest = line.split(": max |A - B| = ")
            value, rest = rest.split(" deg at step ")
            step, t = rest.split(", t = ")
            result[angle] = (float(value), int(step), float(t.removesuffix(" s")))
    assert list(result) == ["alpha", "beta", "gamma", "delta"], f"printed: {stdout!r}"
    return result


def case_compare_runs():
    a = make_run("a")
    b = make_run("b", alpha=("alpha_deg: 1.0", "alpha_deg: 2.0"), gamma=("gamma_deg: -0.05", "gamma_deg: 0.1"))
    png = os.path.join(WORK, "a_b.png")
    done = compare(a, b, png)
    assert done.returncode == 0, f"compare_runs.py a b exited {done.returncode}: {done.stderr}"
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{png} is not a PNG"
    _, ta = csv_text_columns(os.path.join(a, "truth.csv"))
    _, tb = csv_text_columns(os.path.join(b, "truth.csv"))
    printed = printed_differences(done.stdout)
    for angle, (value, step, t) in printed.items():
        d = np.degrees(np.abs(np.array(ta[angle], dtype=float) - np.array(tb[angle], dtype=float)))
        want = (float(d.max()), int(np.argmax(d)), float(ta["t"][int(np.argmax(d))]))
        assert (value, step, t) == want, f"{angle}: printed {(value, step, t)}, numpy on the CSVs {want}"
        assert value > 0, f"{angle}: no difference between runs of different initial conditions"
    same = compare(a, a, os.path.join(WORK, "a_a.png"))
    assert same.returncode == 0, same.stderr
    assert all(v == (0.0, 0, 0.0) for v in printed_differences(same.stdout).values()), same.stdout
    for name, replace, what in (("fine", ("dt: 0.1,", "dt: 0.05,"), "dt: 100000000 ns in"),
                                ("short", ("duration: 180,", "duration: 120,"), "steps: 1800 in")):
        other = make_run(name, change=replace)
        refused = compare(a, other, os.path.join(WORK, name + ".png"))
        assert refused.returncode == 1 and what in refused.stderr, \
            f"a against {name}: exit {refused.returncode}, stderr {refused.stderr!r} (expected {what!r})"
        assert not os.path.exists(os.path.join(WORK, name + ".png"))
        print(f"refused: {refused.stderr.strip()}")
    print(done.stdout, end="")


def expect_error(run_dir, *words):
    """load_run(run_dir) and compare_runs.py on it fail with a message holding every word."""
    try:
        gyro_results.load_run(run_dir)
    except gyro_results.RunFileError as e:
        message = str(e)
    else:
        raise AssertionError(f"load_run({run_dir}) accepted it (expected {words})")
    assert all(w in message for w in words), f"load_run: {message!r} lacks one of {words}"
    refused = compare(run_dir, run_dir, os.path.join(WORK, "bad.png"))
    assert refused.returncode == 1 and message in refused.stderr, f"compare_runs.py: {refused.stderr!r}"
    print(f"refused: {message}")


def broken_copy(good, name, edit):
    """A copy of the run directory `good` with edit(copy) applied."""
    bad = os.path.join(WORK, name)
    shutil.copytree(good, bad)
    edit(bad)
    return bad


def rewrite(path, change):
    with open(path) as f:
        text = f.read()
    changed = change(text)
    assert changed != text, f"{path}: the edit found nothing to change"
    with open(path, "w") as f:
        f.write(changed)


def case_bad_input():
    good = make_run("good")
    expect_error(os.path.join(WORK, "absent"), "absent", "no such run directory")
    for missing in ("vehicle.csv", "summary.json"):
        bad = broken_copy(good, "no_" + missing, lambda d: os.remove(os.path.join(d, missing)))
        expect_error(bad, os.path.join(bad, missing), "missing")
    torques = lambda d: os.path.join(d, "torques.csv")  # noqa: E731
    bad = broken_copy(good, "torn", lambda d: rewrite(torques(d), lambda t: t[:-7]))
    expect_error(bad, torques(bad), "the last row is incomplete")
    cut_row = lambda t: t.replace("\n100,", "\n100,10,1e-3\n101,", 1)  # noqa: E731 a short row inserted
    bad = broken_copy(good, "short_row", lambda d: rewrite(torques(d), cut_row))
    expect_error(bad, torques(bad), "line 102 has 3 fields, the header 6")
    blank = lambda t: t.replace("\n20,", "\n\n20,", 1)  # noqa: E731 numpy alone would skip it
    bad = broken_copy(good, "blank", lambda d: rewrite(torques(d), blank))
    expect_error(bad, torques(bad), "line 22 has 1 field, the header 6")
    half = lambda t: t.replace("\n30,", "\n30.5,", 1)  # noqa: E731
    bad = broken_copy(good, "half_step", lambda d: rewrite(torques(d), half))
    expect_error(bad, torques(bad), "line 32, column step: '30.5' is not an integer")
    nan = lambda t: t.replace("\n7,0.7,", "\n7,nan,", 1)  # noqa: E731
    bad = broken_copy(good, "nan", lambda d: rewrite(torques(d), nan))
    expect_error(bad, torques(bad), "column t at step 7: nan is not finite")
    word = lambda t: t.replace("\n9,0.9,", "\n9,0.9x,", 1)  # noqa: E731
    bad = broken_copy(good, "word", lambda d: rewrite(torques(d), word))
    expect_error(bad, torques(bad), "line 11, column t: '0.9x' is not a number")
    gap = lambda t: t.replace("\n12,", "\n13,", 1)  # noqa: E731
    bad = broken_copy(good, "gap", lambda d: rewrite(torques(d), gap))
    expect_error(bad, torques(bad), "row 12 has step 13, expected 12")
    summary = lambda d: os.path.join(d, "summary.json")  # noqa: E731
    bad = broken_copy(good, "nan_summary", lambda d: rewrite(summary(d), lambda t: t.replace('"wall_s": ', '"wall_s": NaN, "x": ', 1)))
    expect_error(bad, summary(bad), "NaN is not a finite number")


def case_bad_hdf5():
    import h5py
    good = make_run("good", "hdf5")
    h5 = lambda d: os.path.join(d, "run.h5")  # noqa: E731

    def edit(name, change):
        def apply(d):
            with h5py.File(h5(d), "r+") as f:
                change(f)
        return broken_copy(good, name, apply)

    bad = edit("unequal", lambda f: f["torques/m_z"].resize((f["torques/m_z"].shape[0] - 1,)))
    expect_error(bad, h5(bad) + ": /torques: the columns have different lengths", "'m_z': 1800", "'t': 1801")
    bad = edit("nan", lambda f: f["truth/alpha"].__setitem__(5, np.nan))
    expect_error(bad, h5(bad) + ": /truth: column alpha at step 5: nan is not finite")
    bad = edit("no_units", lambda f: f["vehicle/speed"].attrs.__delitem__("units"))
    expect_error(bad, h5(bad) + ": /vehicle/speed: no units attribute")
    bad = edit("no_group", lambda f: f.__delitem__("measurements"))
    expect_error(bad, h5(bad) + ": no group /measurements")

    def float32_t(f):
        t = f["truth/t"][()]
        del f["truth/t"]
        f["truth"].create_dataset("t", data=t.astype(np.float32)).attrs["units"] = "s"
    bad = edit("float32", float32_t)
    expect_error(bad, h5(bad) + ": /truth/t: type float32, expected float64")
    bad = broken_copy(good, "garbage", lambda d: os.truncate(h5(d), 1000))
    expect_error(bad, h5(bad) + ": cannot be opened as HDF5")


def case_load_campaign():
    campaign = os.path.join(WORK, "campaign")
    os.mkdir(campaign)
    for name, alpha in (("k1", "1.0"), ("k2", "2.0"), ("k3", "0.5")):
        shutil.move(make_run(name, alpha=("alpha_deg: 1.0", f"alpha_deg: {alpha}")), campaign)
    table = gyro_results.load_campaign(campaign)
    assert table["run"] == ["k1", "k2", "k3"], table["run"]
    summaries = [json.load(open(os.path.join(campaign, n, "summary.json"))) for n in table["run"]]
    assert table["status"] == ["completed"] * 3
    assert list(table["max_abs_alpha_deg"]) == [s["max_abs_alpha_deg"] for s in summaries]
    initial = [s["configuration"]["gyrosphere"]["initial"]["alpha"] for s in summaries]
    assert list(table["configuration.gyrosphere.initial.alpha"]) == initial
    t_1e = table["t_1e_s"]  # null in every run (3 minutes is too short): masked, never NaN
    assert isinstance(t_1e, list) or bool(np.ma.getmaskarray(t_1e).all()), t_1e
    os.mkdir(os.path.join(campaign, "stray"))
    try:
        gyro_results.load_campaign(campaign)
        raise AssertionError("a subdirectory without summary.json was accepted")
    except gyro_results.RunFileError as e:
        assert os.path.join(campaign, "stray", "summary.json") + ": missing" == str(e), str(e)
    print(f"load_campaign: {len(table)} columns of 3 runs")


shutil.rmtree(WORK, ignore_errors=True)
os.makedirs(WORK)
globals()["case_" + CASE]()
print(f"analysis.{CASE}: passed")

#!/usr/bin/python3
"""The gyrocompass performance suite (deploy/approval.sh calls it; README, "Approval suite").

Each test group is a grid of runs of one scenario (a campaign: deploy/campaign.sh, local mode,
or with --runner direct gyro-sim runs in parallel), judged against the figures of IMO A.424(XI)
(ships), ISO 22090-1 and IMO A.821(19) (high-speed craft). The measured quantity is alpha, the
gyrosphere's azimuth error (truth.csv), in degrees. Writes approval.md, approval.json, plots/.
"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
import time

import h5py
import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
KNOT = 1852.0 / 3600.0
R, U = 6.371e6, 7.292115e-5  # MODEL.md's defaults (the suite's scenarios use them)

# The standards' figures. "seen": read in the source cited (README, "Approval suite");
# "uncertain": not found in a source we could read; the value is the one secondary sources and
# A.821(19)'s parallel clauses give.
SOURCES = {
    "A.821": "IMO A.821(19), Performance standards for gyro-compasses for high-speed craft, 4.1-4.2: "
             "https://puc.overheid.nl/nsi/doc/PUC_2513_14/1/ (read: every figure used)",
    "A.424": "IMO A.424(XI), Performance standards for gyro-compasses (ships, 20 kn, up to 60 deg): "
             "https://vdocuments.site/resolution-a424xi-adopted-on-15-november-1979-performance-standards-for-gyro.html "
             "(only its first page was readable; its dynamic figures, 0.25 deg sec(lat) / 2 deg / 3 deg, are the ones "
             "A.821(19) repeats for 70 kn and secondary sources quote: uncertain)",
    "ISO": "ISO 22090-1:2002, 5.3.3, as the Japan Ship Technology Research Association's draft text gives it: "
           "https://nippon.zaidan.info/seikabutsu/2000/00393/contents/005.htm (0.35 deg sec(lat), 3 deg with at most "
           "2 m/s^2, 4.5 deg up to 20 deg/s at 20 kn; a secondary copy: the published text may differ)",
    "TP3668": "Transport Canada TP 3668, 6.2.3-6.2.5 (A.424's definitions of settled, settle point heading and error): "
              "https://bac-lac.wayback.archive-it.org/web/20061209225326/http://www.tc.gc.ca/marinesafety/TP/Tp3668/6standard.htm",
    "A.824": "IMO A.824(19), devices to indicate speed and distance, 3: error at most 2 % of the speed or 0.2 kn "
             "(https://imorules.com/GUID-CD389CB8-7E6D-4D10-9829-BF3119BF2C50.html; the clause itself was not in the "
             "part read: uncertain)",
}
CRAFT = {
    # speed [kn], rate of turn [deg/s] (the ship's: our choice, A.424 gives none; A.821: 20 deg/s),
    # the IMO resolution whose limits apply, the largest horizontal acceleration (ISO 22090-1).
    "ship": {"speed_kn": 20.0, "turn_deg_s": 3.0, "standard": "A.424", "accel": 2.0},
    "hsc": {"speed_kn": 70.0, "turn_deg_s": 20.0, "standard": "A.821", "accel": 2.0},
}
LIMITS = {  # [deg] (times sec(latitude) where marked), source (None: the craft's), certainty
    "settle_time_h": (6.0, False, "A.821", "seen; A.424 the same up to 60 deg"),
    "settle_point": (0.75, True, "A.821", "seen"),
    "scatter_rms": (0.25, True, "A.821", "seen"),
    "repeatability": (0.25, True, "A.821", "seen"),
    "residual": (0.25, True, None, "A.821: seen; A.424: uncertain; ISO: 0.35"),
    "speed_change": (2.0, False, None, "A.821: seen; A.424: uncertain; ISO: 3"),
    "turn": (3.0, False, None, "A.821: seen; A.424: uncertain; ISO: 4.5"),
}
LATS = [0.0, 30.0, 60.0, 70.0]


def scenario(law, lat, legs, duration, alpha0=0.0, speed_bias=0.0, lat_bias=0.0, name="approval"):
    """A run's scenario: the paper's gyrosphere and gains (section 4), the law under test."""
    leg_text = "\n".join("    - {" + ", ".join(f"{k}: {v!r}" for k, v in leg.items()) + "}" for leg in legs)
    return (f"name: {name}\n"
            "gyrosphere: {model: two_rotor, B: 0.70710678118654752, epsilon_deg: 45, kappa: 0.0016,\n"
            f"             initial: {{alpha_deg: {alpha0!r}, beta_deg: 0, gamma_deg: 0, delta_deg: 0}}}}\n"
            f"correction: {{law: {law}, K: 3.6, mu: 0.005, sigma: 0.04}}\n"
            "vehicle:\n"
            f"  start: {{lat_deg: {lat!r}, lon_deg: 0}}\n"
            "  legs:\n" + leg_text + "\n"
            f"  instruments: {{speed_bias: {speed_bias!r}, speed_scale: 0, lat_bias_deg: {lat_bias!r}}}\n"
            f"cosim: {{dt: 0.1, duration: {duration!r}}}\n"
            "output: {formats: [hdf5]}\n")


class Group:
    """One grid of runs: build(**values) gives a point's scenario; grid lists (campaign key,
    argument of build, values), the first varying slowest (as the campaign's grid)."""

    def __init__(self, name, build, grid, judge):
        self.name, self.build, self.grid, self.judge = name, build, grid, judge

    def points(self):
        combos = [{}]
        for _, arg, values in self.grid:
            combos = [dict(c, **{arg: v}) for c in combos for v in values]
        return combos


# --- the figures ------------------------------------------------------------------------

def load(run_dir):
    with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
        return np.asarray(f["truth/t"]), np.degrees(np.asarray(f["truth/alpha"]))


def classical_along(run_dir, t_from):
    """MODEL.md: the uncorrected compass's speed deviation atan(v_N / (R U cos phi + v_E)),
    averaged over the true motion from t_from (the latitude changes under way)."""
    with h5py.File(os.path.join(run_dir, "run.h5"), "r") as f:
        t, lat, vn, ve = (np.asarray(f["vehicle/" + c]) for c in ("t", "lat", "vn", "ve"))
    m = t >= t_from
    return float(np.degrees(np.mean(np.arctan(vn[m] / (R * U * np.cos(lat[m]) + ve[m])))))


def reading(t, a, at):
    return float(a[int(np.argmin(np.abs(t - at)))])


def settling(t, a):
    """TP 3668 6.2.3-6.2.5: settled when three readings 30 min apart lie within 0.7 deg; the
    settle point heading is the mean of ten readings at 20-min intervals after that."""
    readings = [reading(t, a, 1800.0 * k) for k in range(int(t[-1] // 1800) + 1)]
    for k in range(2, len(readings)):
        trio = readings[k - 2:k + 1]
        if max(trio) - min(trio) < 0.7:
            ts = 1800.0 * k
            ten = [reading(t, a, ts + 1200.0 * j) for j in range(1, 11)]
            if ts + 12000.0 > t[-1] + 1e-6:
                return ts, None, None
            mean = float(np.mean(ten))
            return ts, mean, float(np.sqrt(np.mean((np.array(ten) - mean) ** 2)))
    return None, None, None


def deviation_after(t, a, t_event):
    """The error an event causes (ISO 22090-1 3.13: against the settle point before it)."""
    before = float(np.mean(a[(t >= t_event - 300.0) & (t < t_event)]))
    return float(np.max(np.abs(a[t >= t_event] - before))), before


def limit(kind, lat, craft=None):
    value, secant, source, note = LIMITS[kind]
    scaled = value / math.cos(math.radians(lat)) if secant else value
    src = source or CRAFT[craft]["standard"]
    text = "" if kind == "settle_time_h" or not secant else f" ({value:g} deg x sec {lat:g} deg)"
    return scaled, text, src, note


def row(test, condition, measured, unit, lim, passed, extra=None):
    scaled, text, src, note = lim
    r = {"test": test, "condition": condition, "measured": measured, "unit": unit, "limit": scaled,
         "limit_text": text, "source": src, "certainty": note, "pass": bool(passed)}
    r.update(extra or {})
    return r


# --- the groups -------------------------------------------------------------------------

def groups(law, short):
    lats = [60.0] if short else LATS
    out = []

    def static(lat, alpha0):
        return scenario(law, lat, [{"duration": 18000, "speed": 0, "course_deg": 0}], 18000, alpha0=alpha0)

    def judge_static(runs):
        rows = []
        for lat in lats:
            mine = [r for r in runs if r["values"]["lat"] == lat]
            res = [settling(*load(r["dir"])) for r in mine]
            inits = ", ".join(f"{r['values']['alpha0']:+g}" for r in mine)
            cond = f"at rest, lat {lat:g} deg, initial heading errors {inits} deg"
            times = [x[0] for x in res]
            worst_t = None if None in times else max(times) / 3600.0
            rows.append(row("settling time", cond, worst_t, "h", limit("settle_time_h", lat),
                            worst_t is not None and worst_t <= 6.0))
            spe = [x[1] for x in res]
            ok = None not in spe
            worst = max(abs(x) for x in spe) if ok else None
            rows.append(row("settle point error", cond, worst, "deg", limit("settle_point", lat),
                            ok and worst <= limit("settle_point", lat)[0]))
            rms = max(x[2] for x in res) if ok else None
            rows.append(row("settle point scatter (RMS of 10 readings)", cond, rms, "deg", limit("scatter_rms", lat),
                            ok and rms < limit("scatter_rms", lat)[0]))
            rep = (max(spe) - min(spe)) if ok else None
            rows.append(row("settle point repeatability (run-ups)", cond, rep, "deg", limit("repeatability", lat),
                            ok and rep <= limit("repeatability", lat)[0]))
        return rows

    inits = [10.0] if short else [-10.0, -2.0, 2.0, 10.0]
    out.append(Group("static", static, [("vehicle.start.lat_deg", "lat", lats),
                                       ("gyrosphere.initial.alpha_deg", "alpha0", inits)], judge_static))

    for craft in (["ship"] if short else ["ship", "hsc"]):
        v = CRAFT[craft]["speed_kn"] * KNOT
        rate = CRAFT[craft]["turn_deg_s"]

        def steady(lat, course, v=v, speed_bias=0.0, lat_bias=0.0):
            return scenario(law, lat, [{"duration": 3600, "speed": v, "course_deg": course}], 3600,
                            speed_bias=speed_bias, lat_bias=lat_bias)

        def judge_steady(runs, craft=craft, v=v, kind="residual", what=None):
            rows = []
            for r in runs:
                t, a = load(r["dir"])
                val = r["values"]
                residual = float(np.mean(a[t >= 2400.0]))
                lat, course = val["lat"], val["course"]
                cond = (f"{CRAFT[craft]['speed_kn']:g} kn on {course:g} deg, lat {lat:g} deg" +
                        (f", {what(val)}" if what else ""))
                lim = limit("residual", lat, craft)
                extra = {"signed_deg": residual}
                if law == "speed_uncorrected" and what is None:
                    extra["classical_deg"] = classical_along(r["dir"], 2400.0)
                rows.append(row(f"{'residual steady-state error' if what is None else kind} ({craft})", cond,
                                abs(residual), "deg", lim, abs(residual) <= lim[0], extra))
            return rows

        courses = [0.0] if short else [0.0, 45.0, 90.0, 180.0]
        out.append(Group(f"residual-{craft}", steady, [("vehicle.start.lat_deg", "lat", lats),
                                                      ("vehicle.legs.0.course_deg", "course", courses)], judge_steady))

        # A rapid change of speed by the standard's speed, both ways, at the largest horizontal
        # acceleration ISO 22090-1 allows (2 m/s^2), heading north (where the speed error is largest).
        ramp = math.ceil(v / CRAFT[craft]["accel"] * 10.0) / 10.0

        def speed_change(lat, v=v, ramp=ramp):
            legs = [{"duration": 1200, "speed": v, "course_deg": 0}, {"duration": ramp, "acceleration": -v / ramp},
                    {"duration": 1200}, {"duration": ramp, "acceleration": v / ramp}, {"duration": 1200}]
            return scenario(law, lat, legs, 3600 + 2 * ramp)

        def judge_event(runs, craft=craft, test="rapid change of speed", kind="speed_change", what=None):
            rows = []
            for r in runs:
                t, a = load(r["dir"])
                err, before = deviation_after(t, a, 1200.0)
                lat = r["values"]["lat"]
                rows.append(row(f"{test} ({craft})", what(r["values"]), err, "deg", limit(kind, lat, craft),
                                err <= limit(kind, lat, craft)[0], {"settle_point_before_deg": before}))
            return rows

        sc_what = (lambda val, craft=craft, ramp=ramp:
                   f"{CRAFT[craft]['speed_kn']:g} -> 0 -> {CRAFT[craft]['speed_kn']:g} kn in {ramp:g} s each, "
                   f"on 000 deg, lat {val['lat']:g} deg")
        out.append(Group(f"speed-{craft}", speed_change, [("vehicle.start.lat_deg", "lat", lats)],
                         lambda runs, j=judge_event, w=sc_what: j(runs, what=w)))

        turn_s = 180.0 / rate

        def turn(lat, rate_deg_s, v=v, turn_s=turn_s):
            legs = [{"duration": 1200, "speed": v, "course_deg": 0}, {"duration": turn_s, "turn_rate_deg_s": rate_deg_s},
                    {"duration": 1200}]
            return scenario(law, lat, legs, 2400 + turn_s)

        t_what = (lambda val, craft=craft:
                  f"000 -> 180 deg at {val['rate_deg_s']:+g} deg/s ({'starboard' if val['rate_deg_s'] > 0 else 'port'}), "
                  f"{CRAFT[craft]['speed_kn']:g} kn, lat {val['lat']:g} deg")
        rates = [rate] if short else [rate, -rate]
        out.append(Group(f"turn-{craft}", turn, [("vehicle.start.lat_deg", "lat", lats),
                                                ("vehicle.legs.1.turn_rate_deg_s", "rate_deg_s", rates)],
                         lambda runs, j=judge_event, w=t_what, c=craft: j(runs, test="180-degree turn", kind="turn", what=w)))

        if craft == "ship" and not short:
            # The instruments at the limits: a speed log 2 % of 20 kn off (A.824(19): 2 % or
            # 0.2 kn), a latitude input 1 deg off (no figure found: our choice, uncertain).
            log_err = 0.02 * v
            # Default arguments bind this craft's functions (the loop rebinds the names).
            out.append(Group("speed-log-ship", lambda lat, course, speed_bias, steady=steady:
                             steady(lat, course, speed_bias=speed_bias),
                             [("vehicle.start.lat_deg", "lat", [30.0, 60.0, 70.0]), ("vehicle.legs.0.course_deg", "course", [0.0]),
                              ("vehicle.instruments.speed_bias", "speed_bias", [-log_err, log_err])],
                             lambda runs, judge_steady=judge_steady: judge_steady(runs, kind="speed-log error", what=lambda val:
                                                       f"speed log {val['speed_bias'] / KNOT:+.2f} kn (A.824: 2 %)")))
            out.append(Group("lat-input-ship", lambda lat, course, lat_bias, steady=steady:
                             steady(lat, course, lat_bias=lat_bias),
                             [("vehicle.start.lat_deg", "lat", [30.0, 60.0, 70.0]), ("vehicle.legs.0.course_deg", "course", [0.0]),
                              ("vehicle.instruments.lat_bias_deg", "lat_bias", [-1.0, 1.0])],
                             lambda runs, judge_steady=judge_steady: judge_steady(runs, kind="latitude-input error", what=lambda val:
                                                       f"latitude input {val['lat_bias']:+g} deg (our choice)")))
    return out


# --- running ----------------------------------------------------------------------------

def run_direct(group, out, bin_dir, concurrency):
    def one(i, values):
        d = os.path.join(out, "runs", group.name, f"{i:04d}")
        os.makedirs(d, exist_ok=True)
        path = os.path.join(d, "scenario.yaml")
        with open(path, "w") as f:
            f.write(group.build(**values))
        p = subprocess.run([os.path.join(bin_dir, "gyro-sim"), path, "--out", d], capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{group.name} point {i} ({values}): gyro-sim exit {p.returncode}: {p.stderr.strip()}")
        return {"dir": d, "values": values}
    with concurrent.futures.ThreadPoolExecutor(concurrency) as pool:
        return list(pool.map(lambda iv: one(*iv), enumerate(group.points())))


def run_campaign(group, out, concurrency):
    cdir = os.path.join(out, "campaigns")
    os.makedirs(cdir, exist_ok=True)
    first = {arg: values[0] for _, arg, values in group.grid}
    base = os.path.join(cdir, f"{group.name}.yaml")
    with open(base, "w") as f:
        f.write(group.build(**first))
    cfile = os.path.join(cdir, f"{group.name}.campaign.yaml")
    with open(cfile, "w") as f:
        f.write(f"name: approval-{group.name}\nscenario: {group.name}.yaml\nmode: local\nparameters:\n")
        for key, _, values in group.grid:
            f.write(f"  {key}: {{values: {json.dumps(values)}}}\n")
    rdir = os.path.join(out, "runs", group.name)
    p = subprocess.run([os.path.join(REPO, "deploy", "campaign.sh"), cfile, "--out", rdir, "--concurrency",
                        str(concurrency)], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"campaign {group.name} failed (exit {p.returncode}): {p.stderr.strip()[-2000:]}")
    runs = []
    with open(os.path.join(rdir, "campaign.csv")) as f:
        for r, values in zip(csv.DictReader(f), group.points()):
            for key, arg, _ in group.grid:  # the campaign's grid order is ours: check it
                if not math.isclose(float(r[key]), values[arg], rel_tol=0, abs_tol=1e-12):
                    raise RuntimeError(f"campaign {group.name}: point {r['point']} has {key} = {r[key]}, expected {values[arg]}")
            if r["status"] != "completed":
                raise RuntimeError(f"campaign {group.name}: point {r['point']} {r['status']}")
            runs.append({"dir": os.path.join(rdir, "points", r["point"]), "values": values})
    return runs


# --- the report -------------------------------------------------------------------------

def fmt(x, unit):
    if x is None:
        return "not reached"
    return f"{x:.3g} {unit}" if abs(x) >= 1e-3 or x == 0 else f"{x:.2e} {unit}"


def plots(all_runs, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(os.path.join(out, "plots"), exist_ok=True)
    for name, runs in all_runs.items():
        fig, ax = plt.subplots(figsize=(9, 4.5))
        for r in runs:
            t, a = load(r["dir"])
            step = max(1, len(t) // 4000)
            ax.plot(t[::step] / 60.0, a[::step], lw=0.8,
                    label=", ".join(f"{k}={v:g}" for k, v in r["values"].items()))
        ax.set_xlabel("t [min]")
        ax.set_ylabel("alpha [deg]")
        ax.set_title(f"approval: {name}")
        ax.grid(True, alpha=0.3)
        if len(runs) <= 16:
            ax.legend(fontsize=6, ncol=2)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "plots", f"{name}.png"), dpi=90)
        plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--law", default="roitenberg1965")
    ap.add_argument("--out", required=True)
    ap.add_argument("--short", action="store_true", help="one point per test, the ship's only (CI)")
    ap.add_argument("--runner", choices=("campaign", "direct"), default="campaign")
    ap.add_argument("--concurrency", type=int, default=2)
    ap.add_argument("--bin-dir", default=os.environ.get("GYROCOSIM_BIN_DIR", os.path.join(REPO, "build", "bin")))
    a = ap.parse_args()
    start = time.monotonic()
    os.makedirs(a.out, exist_ok=True)
    rows, all_runs = [], {}
    for g in groups(a.law, a.short):
        print(f"approval: {g.name}: {len(g.points())} runs ({a.runner})", file=sys.stderr, flush=True)
        runs = run_campaign(g, a.out, a.concurrency) if a.runner == "campaign" else run_direct(g, a.out, a.bin_dir, a.concurrency)
        all_runs[g.name] = runs
        rows += g.judge(runs)
    plots(all_runs, a.out)
    wall = time.monotonic() - start
    passed = sum(r["pass"] for r in rows)
    report = {"law": a.law, "short": a.short, "runner": a.runner, "wall_s": wall, "passed": passed,
              "failed": len(rows) - passed, "tests": rows, "sources": SOURCES}
    with open(os.path.join(a.out, "approval.json"), "w") as f:
        json.dump(report, f, indent=1)
    uncorrected = a.law == "speed_uncorrected"
    with open(os.path.join(a.out, "approval.md"), "w") as f:
        f.write(f"# Approval suite: law `{a.law}`{' (short form)' if a.short else ''}\n\n"
                f"{passed} of {len(rows)} tests pass; {sum(len(r) for r in all_runs.values())} runs "
                f"({a.runner}), {wall:.0f} s wall. The figure is the gyrosphere's azimuth error alpha.\n\n")
        f.write("Summary (the worst condition of each test: the largest measured / limit):\n\n"
                "| test | conditions | passed | worst measured | its limit | at |\n|---|---|---|---|---|---|\n")
        kinds = {}
        for r in rows:
            kinds.setdefault(r["test"], []).append(r)
        for test, rs in kinds.items():
            worst = max(rs, key=lambda r: math.inf if r["measured"] is None else r["measured"] / r["limit"])
            f.write(f"| {test} | {len(rs)} | {sum(r['pass'] for r in rs)} | {fmt(worst['measured'], worst['unit'])}"
                    f"{' (classical %.3g)' % abs(worst['classical_deg']) if uncorrected and 'classical_deg' in worst else ''}"
                    f" | {worst['limit']:.3g} {worst['unit']} | {worst['condition']} |\n")
        f.write("\nEvery condition:\n\n| test | condition | measured | limit | source | result |\n|---|---|---|---|---|---|\n")
        for r in rows:
            measured = fmt(r["measured"], r["unit"])
            if uncorrected and "classical_deg" in r:
                measured += f" (classical {abs(r['classical_deg']):.3g})"
            lim = f"{r['limit']:.3g} {r['unit']}{r['limit_text']}"
            f.write(f"| {r['test']} | {r['condition']} | {measured} | {lim} | {r['source']} ({r['certainty']}) | "
                    f"{'pass' if r['pass'] else '**FAIL**'} |\n")
        f.write("\nPlots: " + ", ".join(f"plots/{n}.png" for n in all_runs) + "\n\nSources:\n\n")
        for key, text in SOURCES.items():
            f.write(f"- {key}: {text}\n")
    print(f"approval: {passed}/{len(rows)} pass, {wall:.0f} s; {a.out}/approval.md", file=sys.stderr)


if __name__ == "__main__":
    main()

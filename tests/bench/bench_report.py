#!/usr/bin/env python3
"""deploy/bench.sh's helper (standard library only).

  bench_report.py scenario BASE.yaml STEPS OUT.yaml
      BASE with cosim.duration set to STEPS steps and its legs repeated until they cover them.
  bench_report.py step-times FILE METHOD OUT.json
      Per-step durations from step start times: FILE has one time per line, in nanoseconds
      (the plant's GYROCOSIM_STEP_TIMES file) or "perf script" lines ending in "<sec>.<frac>:"
      (a uprobe on the plant's CVode call, once per step); writes p50/p90/p99/p99.9/max/mean
      in us, the share of steps above 4 x the median and of the time they took, a histogram.
  bench_report.py window-steps FILE WINDOWS.json SKIP_S
      deploy/bench/monitor.sh's figures: the step times of FILE (as above, in ns) split by the
      windows of WINDOWS.json (deploy/bench/monitor-windows.js), the first SKIP_S seconds of
      each left out; prints them as JSON.
  bench_report.py histogram STEPS.json OUT.png
      That histogram as a PNG (log-spaced bins of 10 per decade from 10 us, log counts;
      green: p50, red: p99; ticks at each decade).
  bench_report.py assemble WORK_DIR OUT.json
      Reads the pieces bench.sh left in WORK_DIR, writes bench.json and prints the table.
"""
import bisect
import datetime
import glob
import json
import math
import os
import platform
import re
import subprocess
import sys


def fail(message):
    print(f"bench_report.py: {message}", file=sys.stderr)
    sys.exit(1)


# --- scenario -------------------------------------------------------------------------

def derive_scenario(base, steps, out):
    lines = open(base).read().splitlines()
    cosim = [i for i, l in enumerate(lines) if l.startswith("cosim:")]
    if len(cosim) != 1:
        fail(f"{base}: expected one flow-style line 'cosim: {{dt: ..., duration: ...}}'")
    m = re.search(r"\bdt:\s*([0-9.eE+-]+)", lines[cosim[0]])
    if not m:
        fail(f"{base}: no cosim.dt on the cosim line")
    dt_ns = round(float(m.group(1)) * 1e9)
    legs_at = [i for i, l in enumerate(lines) if l.strip() == "legs:"]
    if len(legs_at) != 1:
        fail(f"{base}: expected one 'legs:' block")
    first = legs_at[0] + 1
    last = first
    while last < len(lines) and lines[last].lstrip().startswith("- {duration:"):
        last += 1
    legs = lines[first:last]
    leg_ns = 0
    for leg in legs:
        d = re.search(r"duration:\s*([0-9.eE+-]+)", leg)
        leg_ns += round(float(d.group(1)) * 1e9)
    if leg_ns <= 0:
        fail(f"{base}: the legs have no duration")
    run_ns = steps * dt_ns
    repeat = max(1, -(-run_ns // leg_ns))
    duration_s = run_ns / 1e9
    cosim_line = re.sub(r"\bduration:\s*[0-9.eE+-]+", f"duration: {duration_s:.10g}", lines[cosim[0]])
    lines[cosim[0]] = cosim_line
    text = lines[:first] + legs * repeat + lines[last:]
    header = [f"# Derived by deploy/bench.sh from {os.path.basename(base)}: {steps} steps, legs x {repeat}."]
    with open(out, "w") as f:
        f.write("\n".join(header + text) + "\n")


# --- step times -----------------------------------------------------------------------

def percentile(sorted_values, p):
    i = max(0, math.ceil(p * len(sorted_values)) - 1)
    return sorted_values[min(i, len(sorted_values) - 1)]


def step_times(path, method, out):
    times = []
    perf_time = re.compile(r"\s(\d+)\.(\d+):")
    for line in open(path):
        line = line.strip()
        if not line:
            continue
        if line.isdigit():
            times.append(int(line))
            continue
        m = perf_time.search(" " + line)
        if m:
            frac = m.group(2)
            times.append(int(m.group(1)) * 10**9 + int(frac.ljust(9, "0")[:9]))
    if len(times) < 3:
        fail(f"{path}: fewer than 3 step times ({len(times)})")
    durations = sorted((b - a) / 1e3 for a, b in zip(times, times[1:]))
    median = percentile(durations, 0.50)
    slow = [d for d in durations if d > 4 * median]
    # Log-spaced bins, 10 per decade from 10 us: the tail spans four decades.
    edges = [10.0 * 10 ** (i / 10) for i in range(0, 61)]
    counts = [0] * (len(edges) - 1)
    for d in durations:
        i = min(len(counts) - 1, max(0, int(math.floor(10 * math.log10(max(d, 10.0) / 10.0)))))
        counts[i] += 1
    result = {
        "method": method,
        "steps_timed": len(durations),
        "p50_us": percentile(durations, 0.50),
        "p90_us": percentile(durations, 0.90),
        "p99_us": percentile(durations, 0.99),
        "p999_us": percentile(durations, 0.999),
        "min_us": durations[0],
        "max_us": durations[-1],
        "mean_us": sum(durations) / len(durations),
        # The tail: steps above 4 x the median, how many and how much of the run's time.
        "slow_fraction": len(slow) / len(durations),
        "slow_time_share": sum(slow) / sum(durations),
        "histogram": {"edges_us": edges, "counts": counts},
    }
    json.dump(result, open(out, "w"))


def window_steps(path, windows_path, skip_s):
    times = [int(line) for line in open(path) if line.strip()]
    windows = json.load(open(windows_path))
    if not windows or times != sorted(times):
        fail(f"{windows_path}: no window, or {path}: times not in order")
    if times[-1] < int(windows[-1]["end_ns"]):
        fail(f"{path}: the run ended before the last window did (give it more steps)")
    p50 = {"none": [], "page": []}
    pooled = {"none": [], "page": []}
    cpu = {"none": [], "page": []}
    for i, w in enumerate(windows):
        begin, end = int(w["begin_ns"]), int(w["end_ns"])
        lo = bisect.bisect_left(times, begin + int(skip_s * 1e9))
        hi = bisect.bisect_left(times, end)
        durations = sorted((b - a) / 1e3 for a, b in zip(times[lo:hi], times[lo + 1:hi + 1]))
        if len(durations) < 1000:
            fail(f"window {i} ({w['kind']}) holds {len(durations)} steps (at least 1000 expected)")
        p50[w["kind"]].append(percentile(durations, 0.50))
        pooled[w["kind"]] += durations
        cpu[w["kind"]].append(100 * w["browser_ticks"] / os.sysconf("SC_CLK_TCK") / ((end - begin) / 1e9))
    if len(p50["none"]) != len(p50["page"]) + 1:
        fail(f"{windows_path}: expected none, page, none, ..., none")
    ratios = [p / ((a + b) / 2) for p, a, b in zip(p50["page"], p50["none"], p50["none"][1:])]
    frames = [w["frames_per_s"] for w in windows if w["kind"] == "page" and w["frames_per_s"] is not None]
    print(json.dumps({
        "cycles": len(p50["page"]), "window_s": round((int(windows[0]["end_ns"]) - int(windows[0]["begin_ns"])) / 1e9, 2),
        "skipped_s": skip_s, "steps_timed": {k: len(v) for k, v in pooled.items()},
        "none_step_p50_us": round(percentile(sorted(pooled["none"]), 0.5), 2),
        "page_step_p50_us": round(percentile(sorted(pooled["page"]), 0.5), 2),
        "page_over_none_ratio": round(median(ratios), 4),
        "ratios": [round(r, 4) for r in ratios],
        "windows_p50_us": {k: [round(x, 2) for x in v] for k, v in p50.items()},
        "page_frames_per_s": round(median(frames), 2) if frames else None,
        "browser_cpu_percent": {k: round(median(v), 1) for k, v in cpu.items()},
    }))


def histogram_png(steps_json, out):
    """The step-time histogram as a PNG (Debian's matplotlib, deploy/setup.sh): steps per bin
    on log-log axes, the p50, p99 and p99.9 marked."""
    import matplotlib
    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt
    h = load(steps_json)
    counts, edges = h["histogram"]["counts"], h["histogram"]["edges_us"]
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    ax.stairs(counts, edges, fill=True, color="#3c5aa0", label="steps per bin")
    for key, name, colour in (("p50_us", "p50", "#1a9641"), ("p99_us", "p99", "#d7191c"),
                              ("p999_us", "p99.9", "#7b3294")):
        ax.axvline(h[key], color=colour, linestyle="--", label=f"{name} {h[key]:.0f} us")
    ax.axvline(4 * h["p50_us"], color="#999999", linestyle=":", label="4 x p50")
    ax.set_xscale("log")
    ax.set_yscale("log")
    used = [i for i, c in enumerate(counts) if c] or [0]
    ax.set_xlim(edges[used[0]] / 1.5, edges[used[-1] + 1] * 1.5)
    ax.set_xlabel("step time [us] (the plant's clock)")
    ax.set_ylabel("steps")
    ax.set_title(f"{h['steps_timed']} steps: mean {h['mean_us']:.1f} us, {100 * h['slow_fraction']:.1f} % above "
                 f"4 x p50 taking {100 * h['slow_time_share']:.0f} % of the time", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)


# --- assemble -------------------------------------------------------------------------

def load(path, required=True):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        if required:
            fail(f"{path}: {e}")
        return None


def median(values):
    v = sorted(values)
    n = len(v)
    return v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])


def probe_overhead(work):
    """Cost of one uprobe hit: gyro-sim with the probe minus without, per step (medians)."""
    with_probe, plain = [], []
    for p in glob.glob(os.path.join(work, "calib.probe.*.summary.json")):
        s = load(p)
        try:
            hits = int(open(p.replace(".summary.json", ".hits")).read().split()[0])
        except (OSError, ValueError, IndexError):
            continue
        if hits == s["steps"]:  # the probe fired once per step: a valid calibration run
            with_probe.append(s["wall_s"] / s["steps"])
    for p in glob.glob(os.path.join(work, "calib.plain.*.summary.json")):
        s = load(p)
        plain.append(s["wall_s"] / s["steps"])
    if not with_probe or not plain:
        return None
    return 1e6 * (median(with_probe) - median(plain))


def tap_overhead(work):
    """The plant's step p50 in the alternated runs with one gyro-tap attached and without
    (deploy/bench.sh, part 5): each pair, and the medians of each side over the pairs."""
    pairs = []
    for i in sorted(int(os.path.basename(p).split(".")[1])
                    for p in glob.glob(os.path.join(work, "tap-pair.*.tap.steps.json"))):
        tap = load(os.path.join(work, f"tap-pair.{i}.tap.steps.json"))
        notap = load(os.path.join(work, f"tap-pair.{i}.notap.steps.json"))
        r = load(os.path.join(work, f"tap-pair.{i}.tap.tap.rusage.json"))
        # The kernel's account (deploy/launch/tap.sh execs gyro-tap: no children).
        cpu_percent = 100.0 * (r["user_s"] + r["sys_s"]) / r["wall_s"]
        pairs.append({"tap_p50_us": tap["p50_us"], "notap_p50_us": notap["p50_us"],
                      "tap_p99_us": tap["p99_us"], "notap_p99_us": notap["p99_us"],
                      "steps": tap["steps_timed"] + 1, "tap_cpu_percent": cpu_percent})
    if not pairs:
        return {}
    tap_p50 = median([p["tap_p50_us"] for p in pairs])
    notap_p50 = median([p["notap_p50_us"] for p in pairs])
    return {"tap_step_p50_us": tap_p50, "notap_step_p50_us": notap_p50, "tap_overhead_ratio": tap_p50 / notap_p50,
            "tap_cpu_percent": median([p["tap_cpu_percent"] for p in pairs]), "tap_pairs": pairs}


def read_loadavg(path):
    try:
        return [float(x) for x in open(path).read().split()[:3]]
    except (OSError, ValueError):
        return None


def machine():
    model = "unknown"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    mem_gb = None
    try:
        for line in open("/proc/meminfo"):
            if line.startswith("MemTotal:"):
                mem_gb = round(int(line.split()[1]) / 1024 / 1024, 1)
    except OSError:
        pass

    def run(*cmd):
        try:
            return subprocess.run(cmd, capture_output=True, text=True, timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""

    return {
        "cpu_model": model,
        "cores": os.cpu_count(),
        "memory_gb": mem_gb,
        "kernel": platform.release(),
        "os": run("sh", "-c", ". /etc/os-release && echo \"$PRETTY_NAME\"") or platform.platform(),
        "fastdds": run("dpkg-query", "-W", "-f=${Version}", "libfastrtps-dev") or None,
        "compiler": (run("c++", "--version").splitlines() or [""])[0] or None,
        "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }


def kernel_figures(path):
    """Median real time of each Google Benchmark (aggregate 'median' when repeated)."""
    data = load(path)
    by_name = {}
    for b in data.get("benchmarks", []):
        name = b.get("run_name", b["name"])
        agg = b.get("aggregate_name")
        if agg not in (None, "median"):
            continue
        if agg is None and name in by_name and by_name[name].get("aggregate_name") == "median":
            continue
        by_name[name] = b
    return by_name


def to_unit(b, unit, field="cpu_time"):
    """A kernel's cost per call: its CPU time by default (preemption by other work on a
    busy machine inflates real_time, not cpu_time; for these single-threaded kernels
    they are equal on a quiet one)."""
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}
    return b[field] * scale[b.get("time_unit", "ns")] / scale[unit]


def assemble(work, out):
    meta = load(os.path.join(work, "meta.json"))
    # The limit is the ping-pong with the services' own waiting scheme: answered in the
    # callback, as the step loop runs the steps (the former scheme is kept beside it).
    ping = load(os.path.join(work, "pingpong-inline.json"))
    ping_slice = load(os.path.join(work, "pingpong.json"), required=False)
    kernels = kernel_figures(os.path.join(work, "kernels.json"))
    cosim = load(os.path.join(work, "cosim.summary.json"))
    steps_t = load(os.path.join(work, "cosim.steps.json"), required=False)
    probe_run = load(os.path.join(work, "cosim-probe.summary.json"), required=False)
    if steps_t is not None and probe_run is not None:
        # The timed run's own mean, to show what the probe costs against the main run.
        steps_t["run_wall_over_steps_us"] = 1e6 * probe_run["wall_s"] / probe_run["steps"]
        steps_t["probe_overhead_us"] = probe_overhead(work)
    equal = open(os.path.join(work, "cosim.equal.txt")).read().strip() == "true"

    services = ["trajectory", "plant", "correction", "logger"]
    rusage = {s: load(os.path.join(work, f"cosim.{s}.rusage.json")) for s in services}
    steps = cosim["steps"]
    dt = cosim["simulated_s"] / steps
    wall = cosim["wall_s"]
    cosim_steps_per_s = steps / wall
    mean_us = 1e6 * wall / steps

    local_voyage = [load(p) for p in sorted(glob.glob(os.path.join(work, "local.voyage.*.summary.json")))]
    local_default = [load(p) for p in sorted(glob.glob(os.path.join(work, "local.default.*.summary.json")))]
    local_rusage = load(os.path.join(work, "local.voyage.0.rusage.json"))
    local_voyage_rusage = [load(p) for p in sorted(glob.glob(os.path.join(work, "local.voyage.*.rusage.json")))]
    local_default_rusage = [load(p) for p in sorted(glob.glob(os.path.join(work, "local.default.*.rusage.json")))]

    def cps(rusages, summaries):
        # Steps per CPU second of the whole process (start-up included): less noisy than wall.
        if not rusages:
            return None
        return median([s["steps"] / (r["user_s"] + r["sys_s"]) for r, s in zip(rusages, summaries)
                       if r["user_s"] + r["sys_s"] > 0])

    def sps(summaries):
        return median([s["steps"] / s["wall_s"] for s in summaries]) if summaries else None

    scaling = []
    for p in glob.glob(os.path.join(work, "scaling.*.summary.json")):
        s = load(p)
        r = load(p.replace(".summary.json", ".rusage.json"))
        scaling.append({"steps": s["steps"], "wall_s": s["wall_s"], "us_per_step": 1e6 * s["wall_s"] / s["steps"],
                        "steps_per_s": s["steps"] / s["wall_s"], "peak_rss_mb": r["maxrss_kb"] / 1024.0,
                        "cpu_s": r["user_s"] + r["sys_s"]})
    scaling.sort(key=lambda x: x["steps"])

    def mb(kb):
        return kb / 1024.0

    def service_rss(prefix):
        def one(r):
            return mb(r["self_hwm_kb"] if r.get("self_hwm_kb", 0) > 0 else r["maxrss_kb"])
        return {f"gyro-{s}": one(load(f"{prefix}.{s}.rusage.json")) for s in services}

    # The distributed run's scaling, and plain against secure (deploy/bench.sh, part 5).
    cosim_scaling = []
    for p in glob.glob(os.path.join(work, "cosim-scaling.*.summary.json")):
        s = load(p)
        cosim_scaling.append({"steps": s["steps"], "wall_s": s["wall_s"], "us_per_step": 1e6 * s["wall_s"] / s["steps"],
                              "peak_rss_mb": service_rss(p[:-len(".summary.json")])})
    cosim_scaling.sort(key=lambda x: x["steps"])
    plain = load(os.path.join(work, "cosim-plain.summary.json"), required=False)
    secure = load(os.path.join(work, "cosim-secure.summary.json"), required=False)
    security = None
    variants = load(os.path.join(work, "security.json"), required=False)
    if variants:
        # deploy/bench/security.sh: the plant's step p50, plain against the chosen governance.
        v = variants["variants"]
        security = {"steps": variants["steps"], "plain_step_us": v["plain"]["p50_us"],
                    "secure_step_us": v["chosen"]["p50_us"], "secure_over_plain": v["chosen"]["over_plain_p50"],
                    "measure": "step p50 (the plant's clock), median of alternated repetitions",
                    "variants": variants}
    elif plain and secure:
        plain_us = 1e6 * plain["wall_s"] / plain["steps"]
        secure_us = 1e6 * secure["wall_s"] / secure["steps"]
        security = {"steps": plain["steps"], "plain_step_us": plain_us, "secure_step_us": secure_us,
                    "secure_over_plain": secure_us / plain_us,
                    "peak_rss_mb_secure": service_rss(os.path.join(work, "cosim-secure"))}

    peak = {f"gyro-{s}": mb(rusage[s]["self_hwm_kb"] if rusage[s]["self_hwm_kb"] > 0 else rusage[s]["maxrss_kb"])
            for s in services}
    peak["gyro-sim"] = mb(local_rusage["maxrss_kb"])
    cpu = {f"gyro-{s}": rusage[s]["self_cpu_s"] if rusage[s]["self_cpu_s"] >= 0 else rusage[s]["user_s"] + rusage[s]["sys_s"]
           for s in services}
    cpu["gyro-sim"] = local_rusage["user_s"] + local_rusage["sys_s"]
    rows = 4 * (steps + 1)

    plant_us = to_unit(kernels["BM_PlantAdvance"], "us")
    law_ns = to_unit(kernels["BM_LawTorques"], "ns")
    p50 = steps_t["p50_us"] if steps_t else None
    p99 = steps_t["p99_us"] if steps_t else None
    tail = lambda k: steps_t.get(k) if steps_t else None
    result = {
        "dds_rtt_p50_us": ping["p50_us"],
        "dds_rtt_p99_us": ping["p99_us"],
        "dds_rtt_mean_us": ping["mean_us"],
        "dds_rtt_samples": ping["samples"],
        "dds_rtt_waiting_scheme": "inline (answered in on_data_available, as the services' step loop)",
        "dds_rtt_slice_p50_us": ping_slice["p50_us"] if ping_slice else None,
        "dds_rtt_slice_p99_us": ping_slice["p99_us"] if ping_slice else None,
        "cosim_step_p50_us": p50,
        "cosim_step_p99_us": p99,
        "cosim_step_p90_us": tail("p90_us"),
        "cosim_step_p999_us": tail("p999_us"),
        "cosim_step_max_us": tail("max_us"),
        "cosim_step_clock_mean_us": tail("mean_us"),
        "cosim_step_slow_fraction": tail("slow_fraction"),
        "cosim_step_slow_time_share": tail("slow_time_share"),
        "cosim_step_histogram": tail("histogram"),
        "cosim_step_histogram_png": "step-histogram.png" if steps_t else None,
        "cosim_step_mean_us": mean_us,
        "cosim_step_timing": steps_t["method"] if steps_t else
            "unavailable: gyro-plant exposes no per-step timing and perf uprobes are not usable here; "
            "cosim_step_mean_us = wall / steps",
        "cosim_step_timed_run": steps_t,
        "cosim_steps": steps,
        "cosim_dt_s": dt,
        "cosim_wall_s": wall,
        "cosim_steps_per_s": cosim_steps_per_s,
        "cosim_rtf": cosim["simulated_s"] / wall,
        "cosim_equals_local": equal,
        "cosim_step_p50_over_rtt_p50": (p50 / ping["p50_us"]) if p50 else None,
        "cosim_step_p50_over_rtt_slice_p50": (p50 / ping_slice["p50_us"]) if p50 and ping_slice else None,
        "cosim_step_mean_over_rtt_mean": mean_us / ping["mean_us"],
        "local_steps_per_s": sps(local_default) if local_default else sps(local_voyage),
        "local_steps_per_s_default": sps(local_default),
        "local_steps_per_s_bench": sps(local_voyage),
        "local_steps_per_cpu_s_default": cps(local_default_rusage, local_default),
        "local_steps_per_cpu_s_bench": cps(local_voyage_rusage, local_voyage),
        "cosim_over_local_time": sps(local_voyage) / cosim_steps_per_s,
        "plant_step_us": plant_us,
        "law_call_ns": law_ns,
        "plant_step_us_real": to_unit(kernels["BM_PlantAdvance"], "us", "real_time"),
        "law_call_ns_real": to_unit(kernels["BM_LawTorques"], "ns", "real_time"),
        "trajectory_at_ns": to_unit(kernels["BM_TrajectoryAt"], "ns"),
        "csv_row_format_ns": to_unit(kernels["BM_FormatRow"], "ns"),
        "csv_rows_per_s": 4e9 / to_unit(kernels["BM_TablesStep"], "ns"),
        "logger_rows_per_s": rows / wall,
        "logger_rows_per_cpu_s": rows / cpu["gyro-logger"] if cpu["gyro-logger"] > 0 else None,
        "peak_rss_mb": peak,
        "cpu_s": cpu,
        "cpu_us_per_step": {k: 1e6 * v / steps for k, v in cpu.items() if k != "gyro-sim"},
        "context_switches_per_step": {f"gyro-{s}": (rusage[s]["voluntary_switches"] + rusage[s]["involuntary_switches"]) / steps
                                      for s in services},
        "process_wall_s": {f"gyro-{s}": rusage[s]["wall_s"] for s in services},
        "scaling": scaling,
        "cosim_scaling": cosim_scaling,
        "security": security,
        **tap_overhead(work),
        "scenario": meta["scenario"],
        "quick": meta["quick"],
        "commit": meta.get("commit"),
        "machine": dict(machine(), loadavg_at_start=meta.get("loadavg_at_start"),
                        loadavg_at_end=read_loadavg(os.path.join(work, "loadavg-end.txt"))),
    }
    with open(out, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    print_table(result)


def fmt(v, spec=".1f"):
    return "n/a" if v is None else format(v, spec)


def print_table(r):
    m = r["machine"]
    print(f"\ngyrocosim benchmark  {m['date']}  {m['cpu_model']}, {m['cores']} cores, Linux {m['kernel']}"
          f"{'  (--quick)' if r['quick'] else ''}")
    load = m.get("loadavg_at_start")
    if load and load[0] > 0.5:
        print(f"  note: load average {load[0]:.2f} at the start (other work on this machine): times are noisy")
    rows = [
        ("DDS round trip p50 / p99 (ping-pong, inline)", f"{fmt(r['dds_rtt_p50_us'])} / {fmt(r['dds_rtt_p99_us'])} us"),
        ("  same, main thread woken per sample (slice)", f"{fmt(r['dds_rtt_slice_p50_us'])} / {fmt(r['dds_rtt_slice_p99_us'])} us"),
        ("co-simulation step p50 / p99", f"{fmt(r['cosim_step_p50_us'])} / {fmt(r['cosim_step_p99_us'])} us"),
        ("  (the uprobe adds about, per step)", f"{fmt((r['cosim_step_timed_run'] or {}).get('probe_overhead_us'))} us"),
        ("co-simulation step mean (wall / steps)", f"{fmt(r['cosim_step_mean_us'])} us"),
        ("step p50 / RTT p50 (target <= 1.3)", fmt(r["cosim_step_p50_over_rtt_p50"], ".2f")),
        ("step p50 / slice RTT p50", fmt(r["cosim_step_p50_over_rtt_slice_p50"], ".2f")),
        ("co-simulation steps/s, RTF at dt = %g s" % r["cosim_dt_s"],
         f"{fmt(r['cosim_steps_per_s'], '.0f')}, {fmt(r['cosim_rtf'], '.0f')}"),
        ("co-simulation files == gyro-sim's", "yes" if r["cosim_equals_local"] else "NO"),
        ("gyro-sim steps/s default.yaml (target >= 100000)", fmt(r["local_steps_per_s_default"], ".0f")),
        ("gyro-sim steps/s bench scenario", fmt(r["local_steps_per_s_bench"], ".0f")),
        ("gyro-sim steps per CPU-s default / bench", f"{fmt(r['local_steps_per_cpu_s_default'], '.0f')} / "
                                                     f"{fmt(r['local_steps_per_cpu_s_bench'], '.0f')}"),
        ("plant advance() per step", f"{fmt(r['plant_step_us'], '.2f')} us"),
        ("law torques() per call", f"{fmt(r['law_call_ns'], '.1f')} ns"),
        ("CSV row formatting", f"{fmt(r['csv_row_format_ns'], '.0f')} ns"),
        ("logger rows/s sustained (run) / per CPU-s", f"{fmt(r['logger_rows_per_s'], '.0f')} / {fmt(r['logger_rows_per_cpu_s'], '.0f')}"),
    ]
    width = max(len(a) for a, _ in rows)
    for a, b in rows:
        print(f"  {a:<{width}}  {b}")
    print(f"  {'process':<16}{'CPU s':>8}{'CPU us/step':>13}{'peak RSS MB':>13}")
    for p, c in r["cpu_s"].items():
        per = r["cpu_us_per_step"].get(p)
        print(f"  {p:<16}{c:>8.2f}{fmt(per):>13}{r['peak_rss_mb'][p]:>13.1f}")
    print(f"  {'gyro-sim scaling':<16}{'steps':>10}{'wall s':>9}{'us/step':>9}{'peak RSS MB':>13}")
    for s in r["scaling"]:
        print(f"  {'':<16}{s['steps']:>10}{s['wall_s']:>9.3f}{s['us_per_step']:>9.2f}{s['peak_rss_mb']:>13.1f}")
    print(f"  {'distributed':<16}{'steps':>10}{'wall s':>9}{'us/step':>9}  peak RSS MB trajectory/plant/correction/logger")
    for s in r["cosim_scaling"]:
        rss = "/".join(f"{s['peak_rss_mb'][f'gyro-{x}']:.1f}" for x in ("trajectory", "plant", "correction", "logger"))
        print(f"  {'':<16}{s['steps']:>10}{s['wall_s']:>9.3f}{s['us_per_step']:>9.1f}  {rss}")
    if r.get("tap_pairs"):
        print(f"  one gyro-tap attached, {len(r['tap_pairs'])} alternated pairs of {r['tap_pairs'][0]['steps']} steps: "
              f"step p50 {r['tap_step_p50_us']:.1f} us against {r['notap_step_p50_us']:.1f} us without "
              f"(x {r['tap_overhead_ratio']:.3f}); the tap used {r['tap_cpu_percent']:.1f} % of a CPU")
    sec = r.get("security")
    if sec:
        print(f"  security, {sec['steps']} steps: plain {sec['plain_step_us']:.1f} us/step, secure "
              f"{sec['secure_step_us']:.1f} us/step (x {sec['secure_over_plain']:.2f})")


def main(argv):
    if len(argv) >= 2 and argv[1] == "scenario" and len(argv) == 5:
        derive_scenario(argv[2], int(argv[3]), argv[4])
    elif len(argv) >= 2 and argv[1] == "step-times" and len(argv) == 5:
        step_times(argv[2], argv[3], argv[4])
    elif len(argv) >= 2 and argv[1] == "window-steps" and len(argv) == 5:
        window_steps(argv[2], argv[3], float(argv[4]))
    elif len(argv) >= 2 and argv[1] == "histogram" and len(argv) == 4:
        histogram_png(argv[2], argv[3])
    elif len(argv) >= 2 and argv[1] == "assemble" and len(argv) == 4:
        assemble(argv[2], argv[3])
    else:
        fail("usage: see the docstring at the top of this file")


if __name__ == "__main__":
    main(sys.argv)

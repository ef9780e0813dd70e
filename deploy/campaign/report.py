"""What a campaign produces from its points' point.json: campaign.csv, campaign.h5, stats.json,
the printed table and the plots (PNG, matplotlib's Agg backend: no display needed)."""
import csv
import hashlib
import math
import os

import numpy as np

from point import read_point, write_json, point_dir

STATS = ("count", "mean", "std", "min", "p5", "p50", "p95", "max")


def rows(campaign_dir, plan):
    """One dict per point: point, the parameters' values, status, the metrics, wall_s, reason."""
    out = []
    for p in plan["points"]:
        rec = read_point(point_dir(campaign_dir, p["id"]))
        row = {"point": p["id"], **p["values"], "status": rec["status"] if rec else "pending",
               "wall_s": rec["wall_s"] if rec else None, "reason": rec.get("reason") if rec else None}
        for m in plan["metric_names"]:
            row[m] = (rec.get("metrics") or {}).get(m) if rec else None
        out.append(row)
    return out


def columns(plan):
    return ["point"] + [p["key"] for p in plan["parameters"]] + ["status"] + plan["metric_names"] + ["wall_s"]


def _text(v):
    if v is None:
        return ""
    return repr(v) if isinstance(v, float) else str(v)   # repr: the shortest exact decimal


def write_csv(path, plan, table):
    tmp = path + ".tmp"
    with open(tmp, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns(plan))
        for row in table:
            w.writerow([_text(row[c]) for c in columns(plan)])
    os.replace(tmp, path)


def write_h5(path, plan, table):
    """campaign.h5: one dataset per campaign.csv column (numbers float64, NaN where null; text
    as UTF-8 strings), so that gyro_results.load_campaign and h5py read the table whole."""
    import h5py
    tmp = path + ".tmp"
    with h5py.File(tmp, "w") as h5:
        h5.attrs["campaign"] = plan["name"]
        for c in columns(plan):
            values = [row[c] for row in table]
            if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
                h5.create_dataset(c, data=np.array([np.nan if v is None else v for v in values], dtype=np.float64))
            else:
                h5.create_dataset(c, data=[_text(v) for v in values], dtype=h5py.string_dtype())
    os.replace(tmp, path)


def describe(values):
    x = np.array([v for v in values if v is not None], dtype=np.float64)
    if x.size == 0:
        return {"count": 0, **{k: None for k in STATS[1:]}}
    p5, p50, p95 = np.percentile(x, [5, 50, 95])
    return {"count": int(x.size), "mean": float(x.mean()), "std": float(x.std(ddof=1)) if x.size > 1 else None,
            "min": float(x.min()), "p5": float(p5), "p50": float(p50), "p95": float(p95), "max": float(x.max())}


def statistics(plan, table):
    """Per metric over the completed points; and grouped by each parameter with listed values."""
    done = [r for r in table if r["status"] == "completed"]
    stats = {"campaign": plan["name"], "points": len(table),
             "status": {s: sum(r["status"] == s for r in table) for s in ("completed", "failed", "interrupted", "pending")},
             "std": "sample standard deviation (n - 1); percentiles linearly interpolated (numpy)",
             "metrics": {m: describe([r[m] for r in done]) for m in plan["metric_names"]},
             "by_parameter": {},
             "failures": [{"point": r["point"], "status": r["status"], "reason": r["reason"]}
                          for r in table if r["status"] in ("failed", "interrupted")]}
    for p in plan["parameters"]:
        if p["listed"] is None:
            continue
        groups = {}
        for v in p["listed"]:
            members = [r for r in done if r[p["key"]] == v]
            groups[_text(v)] = {m: describe([r[m] for r in members]) for m in plan["metric_names"]}
        stats["by_parameter"][p["key"]] = groups
    return stats


def _fmt(v):
    if v is None:
        return "-"
    return str(v) if isinstance(v, int) else f"{v:.6g}"


def table_text(stats):
    """The printed table: every metric over all points, then grouped by each listed parameter."""
    head = ["metric", "group"] + list(STATS)
    lines = []
    for m, s in stats["metrics"].items():
        lines.append([m, "all"] + [_fmt(s[k]) for k in STATS])
    for key, groups in stats["by_parameter"].items():
        for m in stats["metrics"]:
            for value, by_metric in groups.items():
                lines.append([m, f"{key}={value}"] + [_fmt(by_metric[m][k]) for k in STATS])
    widths = [max(len(x) for x in col) for col in zip(head, *lines)]
    fmt = lambda row: "  ".join(c.ljust(w) if i < 2 else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths)))
    s = stats["status"]
    title = (f"campaign {stats['campaign']}: {stats['points']} points, {s['completed']} completed, "
             f"{s['failed']} failed, {s['interrupted'] + s['pending']} not run to an end")
    return "\n".join([title, fmt(head)] + [fmt(r) for r in lines])


def _series_parameter(plan):
    """A parameter of text values (a law, say): the plots draw one series per value."""
    for p in plan["parameters"]:
        if p["listed"] is not None and 2 <= len(p["listed"]) <= 8 and all(isinstance(v, str) for v in p["listed"]):
            return p
    return None


def plots(directory, plan, table):
    """plots/hist_<metric>.png and plots/<metric>_vs_<parameter>.png, completed points only;
    with a parameter of text values (two laws), one series per value on each plot."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    os.makedirs(directory, exist_ok=True)
    done = [r for r in table if r["status"] == "completed"]
    series = _series_parameter(plan)
    groups = [(f"{series['key']}={v}", [r for r in done if r[series["key"]] == v]) for v in series["listed"]] \
        if series else [(None, done)]
    written = []
    for m in plan["metric_names"]:
        if not any(r[m] is not None for r in done):
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        for label, members in groups:
            x = [r[m] for r in members if r[m] is not None]
            if x:
                ax.hist(x, bins=max(5, min(30, int(math.sqrt(len(x))) + 1)), alpha=0.6, label=label)
        ax.set_xlabel(m)
        ax.set_ylabel("points")
        ax.set_title(f"{plan['name']}: {m}")
        if series:
            ax.legend(fontsize=8)
        written.append(_save(fig, plt, os.path.join(directory, f"hist_{m}.png")))
        for p in plan["parameters"]:
            if series and p["key"] == series["key"]:
                continue
            # One series per value of the text parameter, else of another listed one (a grid's
            # other axis), so that points of different settings are told apart.
            by = series or next((q for q in plan["parameters"] if q["key"] != p["key"] and q["listed"] is not None
                                 and 2 <= len(q["listed"]) <= 8), None)
            lines = [(f"{by['key']}={v}", [r for r in done if r[by["key"]] == v]) for v in by["listed"]] \
                if by else [(None, done)]
            fig, ax = plt.subplots(figsize=(6, 4))
            for label, members in lines:
                pts = [(r[p["key"]], r[m]) for r in members if r[m] is not None]
                if pts and all(isinstance(a, (int, float)) for a, _ in pts):
                    ax.plot([a for a, _ in pts], [b for _, b in pts], "o", ms=4, alpha=0.7, label=label)
                elif pts:
                    names = sorted({str(a) for a, _ in pts})
                    ax.plot([names.index(str(a)) for a, _ in pts], [b for _, b in pts], "o", ms=4, label=label)
                    ax.set_xticks(range(len(names)), names)
            ax.set_xlabel(p["key"])
            ax.set_ylabel(m)
            ax.set_title(f"{plan['name']}: {m} against {p['key']}")
            if by:
                ax.legend(fontsize=7)
            written.append(_save(fig, plt, os.path.join(directory, f"{m}_vs_{p['key']}.png")))
    return written


def _save(fig, plt, path):
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def write_all(campaign_dir, plan):
    table = rows(campaign_dir, plan)
    write_csv(os.path.join(campaign_dir, "campaign.csv"), plan, table)
    write_h5(os.path.join(campaign_dir, "campaign.h5"), plan, table)
    stats = statistics(plan, table)
    write_json(os.path.join(campaign_dir, "stats.json"), stats)
    # The plots take seconds (matplotlib): drawn again only when campaign.csv changed.
    with open(os.path.join(campaign_dir, "campaign.csv"), "rb") as f:
        digest = hashlib.sha256(f.read()).hexdigest()
    stamp = os.path.join(campaign_dir, "plots", ".campaign.csv.sha256")
    if not os.path.exists(stamp) or open(stamp).read() != digest:
        plots(os.path.join(campaign_dir, "plots"), plan, table)
        with open(stamp, "w") as f:
            f.write(digest)
    return stats

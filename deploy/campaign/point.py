#!/usr/bin/python3
"""One point of a campaign, the same way whichever engine runs it:
    deploy/campaign/point.py CAMPAIGN_DIR INDEX --domain N --slots K
(the local engine starts it for each point, a Slurm array task runs it with its task id).

It takes the point's lock (points/<id>/.lock, held by every process of the run through an
inherited descriptor, so no two runs ever write one directory, even after a killed runner),
empties the directory but for scenario.yaml, runs the point (gyro-sim, or deploy/run.sh with the
four services in a partition of their own on the first free of K domains from N), and writes point.json last,
atomically: its outcome, the reason of a failure, the metrics, the files' sizes. A directory
without point.json is torn (killed mid-run) and is run again.
"""
import ctypes
import fcntl
import json
import os
import signal
import socket
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
TABLES = ("truth", "measurements", "torques", "vehicle")   # as gyro_results.TABLES (numpy: imported when needed)
KEEP = ("scenario.yaml", ".lock")
LOCK_WAIT_S = 120   # a previous run's processes still going (a killed runner's children stop on SIGTERM)


def bin_dir():
    return os.environ.get("GYROCOSIM_BIN_DIR") or os.path.join(REPO, "build", "bin")


def point_dir(campaign_dir, point_id):
    return os.path.join(campaign_dir, "points", point_id)


def write_json(path, value):
    """Written whole or not at all (rename), so a reader never sees half a file."""
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(value, f, indent=1, allow_nan=False)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def read_point(directory):
    """point.json as a dict, or None if it is missing or unreadable (a torn point)."""
    try:
        with open(os.path.join(directory, "point.json"), encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def table_sizes(directory):
    return {name: os.path.getsize(os.path.join(directory, name))
            for name in [t + ".csv" for t in TABLES] + ["run.h5", "summary.json"]
            if os.path.exists(os.path.join(directory, name))}


def verify(directory, record=None):
    """None if the point's run directory is complete (summary completed, every CSV holding
    rows + 1 whole lines and, given its point.json, each file its recorded size), else why not."""
    try:
        with open(os.path.join(directory, "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        return f"summary.json unreadable ({e})"
    if summary.get("status") != "completed":
        return f"summary.json says status {summary.get('status')!r}"
    rows = summary.get("rows")
    if rows != summary.get("steps", -2) + 1:
        return f"summary.json has rows {rows}, steps {summary.get('steps')}"
    present = [t for t in TABLES if os.path.exists(os.path.join(directory, t + ".csv"))]
    if not present and not os.path.exists(os.path.join(directory, "run.h5")):
        return "neither the CSV tables nor run.h5 are there"
    for t in present:
        with open(os.path.join(directory, t + ".csv"), "rb") as f:
            data = f.read()
        lines = data.count(b"\n")
        if lines != rows + 1 or not data.endswith(b"\n"):
            return f"{t}.csv has {lines} lines, expected {rows + 1}"
    if record is not None and record.get("files") != table_sizes(directory):
        return f"the files' sizes changed since the point finished ({record.get('files')} -> {table_sizes(directory)})"
    return None


def truth_column(directory, column):
    """One column of the truth table: from run.h5 if there (two datasets, not the run's four
    tables: the 3-hour voyage's load_run took 1.8 s), else gyro_results' reader of truth.csv."""
    import numpy as np
    h5 = os.path.join(directory, "run.h5")
    if os.path.exists(h5):
        import h5py
        with h5py.File(h5, "r") as f:
            x = f["truth"][column][()]
        if x.dtype != np.float64 or not np.all(np.isfinite(x)):
            raise ValueError(f"{h5}: /truth/{column} is not float64 or holds a value that is not finite")
        return x
    sys.path.insert(0, os.path.join(REPO, "deploy", "analysis"))
    import gyro_results
    return gyro_results.load_run(directory, source="csv")["truth"][column]


def metrics(directory, summary, user_metrics):
    """The built-in metrics (summary.json's) and the campaign file's own over truth.csv."""
    values = {k: summary.get(k) for k in ("max_abs_alpha_deg", "final_alpha_deg", "t_1e_s", "t_1pct_settle_s")}
    if user_metrics:
        t = truth_column(directory, "t")
        for m in user_metrics:
            x = truth_column(directory, m["column"])
            if m["reduce"] == "final":
                values[m["name"]] = float(x[-1])
                continue
            keep = (t >= (m["from"] if m["from"] is not None else -1.0)) & \
                   (t <= (m["to"] if m["to"] is not None else float("inf")))
            w = x[keep]
            if w.size == 0:        # the window lies outside this run: not applicable, like t_1e_s
                values[m["name"]] = None
            elif m["reduce"] == "max_abs":
                values[m["name"]] = float(abs(w).max())
            elif m["reduce"] == "rms":
                values[m["name"]] = float((w * w).mean() ** 0.5)
            else:
                values[m["name"]] = float(w.mean())
    return values


def die_with_parent():
    # PR_SET_PDEATHSIG: if this program is SIGKILLed, its run gets SIGTERM and stops.
    ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGTERM)


def classify(code, log_text, summary):
    """(status, reason): completed, failed (the point's own failure: kept, --retry-failed reruns
    it) or interrupted (a signal, a killed service: the point is run again on --resume)."""
    if code == 0:
        return "completed", None
    lines = [l for l in log_text.replace("\r", "\n").splitlines() if l.strip() and not l.startswith("t = ")]
    killed = code >= 128 or code < 0 or any(
        ("was killed" in l or "died of signal" in l or "interrupted" in l or "the services lost" in l)
        for l in lines if l.startswith("run.sh:"))
    error = (summary or {}).get("error")
    if not error:
        errors = [l for l in lines if "error" in l or "failed" in l or "FAIL" in l] or lines
        error = errors[-1] if errors else f"exit {code}"
    return ("interrupted" if killed else "failed"), f"exit {code}: {error}"


def take_lock(paths):
    """The descriptor of the first of these files this process could flock, waiting up to
    LOCK_WAIT_S for one; None after that."""
    fds = [os.open(p, os.O_RDWR | os.O_CREAT, 0o666) for p in paths]
    deadline = time.monotonic() + LOCK_WAIT_S
    while time.monotonic() < deadline:
        for fd in fds:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
                for other in fds:
                    if other != fd:
                        os.close(other)
                return fd, paths[fds.index(fd)]
            except BlockingIOError:
                pass
        time.sleep(0.2)
    return None, None


def domain_locks(domain, slots):
    """One DDS domain per run at a time on a host: a distributed point takes the first free of
    domains domain .. domain + slots - 1 (a host-wide lock file each). Why not every run on
    one domain: deploy/run.sh removes the domain's shared-memory port files that no process
    maps, at its start and end, and so can take the files of another run starting on that
    domain at that moment (seen here: a run whose correction never discovered its trajectory).
    The runs stay in partitions of their own run ids as well."""
    return [os.path.join(os.environ.get("GYROCOSIM_LOCK_DIR", "/tmp"), f"gyrocosim-domain-{d}.lock")
            for d in range(domain, domain + slots)]


def run(campaign_dir, index, domain, slots):
    with open(os.path.join(campaign_dir, "plan.json"), encoding="utf-8") as f:
        plan = json.load(f)
    point = plan["points"][index]
    directory = point_dir(campaign_dir, point["id"])
    lock, _ = take_lock([os.path.join(directory, ".lock")])
    if lock is None:
        print(f"point.py: point {point['id']}: {directory} is still used by another run "
              f"after {LOCK_WAIT_S} s (see lsof {directory}/.lock)", file=sys.stderr)
        return 1
    locks = [lock]
    if plan["mode"] == "distributed":
        domain_lock, path = take_lock(domain_locks(domain, slots))
        if domain_lock is None:
            print(f"point.py: point {point['id']}: domains {domain}..{domain + slots - 1} all busy for "
                  f"{LOCK_WAIT_S} s (lock files {domain_locks(domain, slots)})", file=sys.stderr)
            return 1
        domain = int(path.rsplit("-", 1)[1].split(".")[0])
        locks.append(domain_lock)
    for name in os.listdir(directory):
        if name not in KEEP:
            path = os.path.join(directory, name)
            subprocess.run(["rm", "-rf", path], check=True)
    os.makedirs(os.path.join(directory, "logs"))
    scenario = os.path.join(directory, "scenario.yaml")
    if plan["mode"] == "local":
        command = [os.path.join(bin_dir(), "gyro-sim"), scenario, "--out", directory]
    else:
        command = [os.path.join(REPO, "deploy", "run.sh"), scenario, "--out", directory, "--domain", str(domain)]
    env = dict(os.environ, GYROCOSIM_BIN_DIR=bin_dir())
    log_path = os.path.join(directory, "logs", "point.log")
    begin = time.monotonic()
    started = time.time()
    with open(log_path, "wb") as log:
        for fd in locks:   # every process of the run holds the locks while it lives
            os.set_inheritable(fd, True)
        child = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                 env=env, pass_fds=tuple(locks), preexec_fn=die_with_parent)

        def forward(signum, _frame):
            child.send_signal(signal.SIGTERM)
        signal.signal(signal.SIGTERM, forward)
        signal.signal(signal.SIGINT, forward)
        code = child.wait()
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
    wall = time.monotonic() - begin
    with open(log_path, encoding="utf-8", errors="replace") as f:
        log_text = f.read()
    summary = None
    try:
        with open(os.path.join(directory, "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError):
        pass
    status, reason = classify(code, log_text, summary)
    if status == "completed":
        problem = verify(directory)
        if problem:
            status, reason = "failed", f"the run said it completed, but {problem}"
    record = {"point": point["id"], "index": index, "status": status, "reason": reason, "exit_code": code,
              "wall_s": wall, "started_utc": time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(started)) + f".{int(started % 1 * 1000):03d}Z",
              "host": socket.gethostname(), "slurm_task": (f"{os.environ['SLURM_ARRAY_JOB_ID']}_{os.environ.get('SLURM_ARRAY_TASK_ID')}"
                                 if "SLURM_ARRAY_JOB_ID" in os.environ else None),
              "metrics": None, "files": None}
    if status == "completed":
        try:
            record["metrics"] = metrics(directory, summary, plan["metrics"])
        except ValueError as e:   # gyro_results.RunFileError: a table it will not hand on
            record.update(status="failed", reason=f"metrics: {e}")
        record["files"] = table_sizes(directory)
    write_json(os.path.join(directory, "point.json"), record)
    return 0 if status == "completed" else 3 if status == "failed" else 1


def main(argv):
    if len(argv) != 6 or argv[2] != "--domain" or argv[4] != "--slots":
        print("usage: deploy/campaign/point.py CAMPAIGN_DIR INDEX --domain N --slots K", file=sys.stderr)
        return 1
    return run(argv[0], int(argv[1]), int(argv[3]), int(argv[5]))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/python3
"""The campaign runner (deploy/campaign.sh calls it; usage there and in README, "Campaigns").

A campaign directory: campaign.yaml (a copy of the file), plan.json (the points, written last
when the campaign is created: a directory with plan.json is a campaign), points/<id>/ (each
point's scenario.yaml, its run directory, point.json once it ended), campaign.csv, campaign.h5,
stats.json, plots/, slurm/ (the Slurm engine's script, job ids and task logs).
"""
import argparse
import fcntl
import json
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time

import campaign_file
import point as point_mod
import report

REPO = point_mod.REPO
POLL_S = 0.2


def say(*args):
    print("campaign:", *args, file=sys.stderr, flush=True)


class Progress:
    """The progress line: points done, failed, running, ETA (stderr; redrawn on a terminal,
    a line per finished point otherwise)."""

    def __init__(self, total, already):
        self.total, self.already, self.begin = total, already, time.monotonic()
        self.tty = sys.stderr.isatty()
        self.last = None

    def show(self, done, failed, running, final=False):
        finished_now = done + failed - self.already
        left = self.total - done - failed
        elapsed = time.monotonic() - self.begin
        eta = "-" if finished_now <= 0 else _duration(elapsed / finished_now * left)
        line = f"{done}/{self.total} done, {failed} failed, {running} running, ETA {eta}"
        if self.tty:
            print(f"\r\033[Kcampaign: {line}", end="\n" if final else "", file=sys.stderr, flush=True)
        elif (done, failed) != self.last:
            say(line)
        self.last = (done, failed)


def _duration(s):
    s = int(round(s))
    return f"{s // 3600}h{s % 3600 // 60:02d}m" if s >= 3600 else f"{s // 60}m{s % 60:02d}s"


def lock_campaign(directory):
    """One runner per campaign directory (flock, released by the kernel when the runner dies)."""
    fd = os.open(os.path.join(directory, ".runner.lock"), os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        holder = open(os.path.join(directory, ".runner.lock")).read().strip()
        raise SystemExit(f"campaign: {directory} is being run by another runner ({holder or 'pid unknown'})")
    os.ftruncate(fd, 0)
    os.write(fd, f"pid {os.getpid()}\n".encode())
    return fd


def plan_of(campaign):
    return {"name": campaign.name, "mode": campaign.mode, "design": campaign.design, "seed": campaign.seed,
            "campaign_file": campaign.path, "base_scenario": campaign.scenario_path,
            "parameters": [{"key": p.key, "kind": p.kind, "listed": p.listed} for p in campaign.parameters],
            "metrics": [{"name": m.name, "column": m.column, "reduce": m.reduce, "from": m.t_from, "to": m.t_to}
                        for m in campaign.metrics],
            "metric_names": campaign.metric_names(),
            "points": [{"index": p.index, "id": p.id, "values": p.values} for p in campaign.points]}


def reader_key(key):
    """A dotted key as the scenario's reader names it: vehicle.legs.1.speed -> vehicle.legs[1].speed."""
    return re.sub(r"[.]([0-9]+)(?=[.]|$)", r"[\1]", key)


def validate_points(campaign, directory, concurrency):
    """Every point's scenario through the scenario file's own reader (gyro-sim --print-lease
    reads and checks the whole file, starts nothing), several at once. Returns the errors."""
    gyro_sim = os.path.join(point_mod.bin_dir(), "gyro-sim")
    if not os.access(gyro_sim, os.X_OK):
        raise SystemExit(f"campaign: {gyro_sim} not found: build first (or set GYROCOSIM_BIN_DIR)")
    errors, running = [], []
    todo = list(campaign.points)
    while todo or running:
        while todo and len(running) < max(2, concurrency):
            p = todo.pop(0)
            path = os.path.join(point_mod.point_dir(directory, p.id), "scenario.yaml")
            running.append((p, subprocess.Popen([gyro_sim, path, "--print-lease"], stdout=subprocess.DEVNULL,
                                                stderr=subprocess.PIPE, text=True)))
        p, proc = running.pop(0)
        _, err = proc.communicate()
        if proc.returncode != 0:
            message = err.strip().replace("gyro-sim: configuration error: ", "")
            # The scenario's key, if swept, is where the campaign file sets it.
            where = [f"{campaign.path}:{pp.line} sets {pp.key} = {campaign_file.yaml_scalar(p.values[pp.key])}"
                     for pp in campaign.parameters
                     if f": {pp.key}:" in message or f": {reader_key(pp.key)}:" in message]
            errors.append(f"point {p.id}: {message}" + (f" ({'; '.join(where)})" if where else ""))
    return errors


def create(args):
    try:
        campaign = campaign_file.load(args.campaign)
    except campaign_file.CampaignError as e:
        raise SystemExit(f"campaign: {e}")
    directory = args.out or os.path.join(REPO, "runs", "campaigns",
                                         f"{campaign.name}-{time.strftime('%Y%m%dT%H%M%SZ', time.gmtime())}")
    if os.path.exists(directory) and os.listdir(directory):
        if os.path.exists(os.path.join(directory, "plan.json")):
            raise SystemExit(f"campaign: {directory} holds a campaign already (to go on with it: --resume {directory})")
        if not set(os.listdir(directory)) <= {"campaign.yaml", "points", ".runner.lock"}:
            raise SystemExit(f"campaign: {directory} exists and is not empty")
        lock_campaign(directory)   # refuses if a runner is creating it right now
        say(f"{directory}: a campaign killed before its points were validated: made again")
        shutil.rmtree(directory)
    os.makedirs(directory, exist_ok=True)
    directory = os.path.abspath(directory)
    lock = lock_campaign(directory)
    shutil.copyfile(campaign.path, os.path.join(directory, "campaign.yaml"))
    for p in campaign.points:
        pdir = point_mod.point_dir(directory, p.id)
        os.makedirs(pdir)
        with open(os.path.join(pdir, "scenario.yaml"), "w", encoding="utf-8") as f:
            f.write(campaign.point_scenario(p))
    errors = validate_points(campaign, directory, args.concurrency)
    if errors:
        for e in errors[:20]:
            say(e)
        if len(errors) > 20:
            say(f"... and {len(errors) - 20} more")
        shutil.rmtree(directory)
        raise SystemExit(f"campaign: {len(errors)} of {len(campaign.points)} points have an invalid scenario: nothing was run")
    plan = plan_of(campaign)
    point_mod.write_json(os.path.join(directory, "plan.json"), plan)
    say(f"{campaign.name}: {len(campaign.points)} points ({campaign.design}, {campaign.mode}), "
        f"every scenario valid; directory {directory}")
    return directory, plan, lock


def resume(args):
    directory = os.path.abspath(args.resume)
    plan_path = os.path.join(directory, "plan.json")
    if not os.path.exists(plan_path):
        raise SystemExit(f"campaign: --resume {directory}: no plan.json there (not a campaign directory, "
                         "or it was killed before its points were validated: start it again)")
    lock = lock_campaign(directory)
    with open(plan_path, encoding="utf-8") as f:
        plan = json.load(f)
    if args.campaign:
        with open(args.campaign, encoding="utf-8") as a, open(os.path.join(directory, "campaign.yaml"), encoding="utf-8") as b:
            if a.read() != b.read():
                raise SystemExit(f"campaign: {args.campaign} differs from the file {directory} was made from "
                                 f"({directory}/campaign.yaml): --resume goes on with the campaign as it was")
    return directory, plan, lock


def to_run(directory, plan, retry_failed):
    """The points still to run: torn, interrupted or never started ones (and the failed ones
    with --retry-failed). Completed ones are verified first; one that no longer is is rerun."""
    todo, counts = [], {"completed": 0, "failed": 0}
    for p in plan["points"]:
        pdir = point_mod.point_dir(directory, p["id"])
        rec = point_mod.read_point(pdir)
        status = rec["status"] if rec else None
        if status == "completed":
            problem = point_mod.verify(pdir, rec)
            if problem is None:
                counts["completed"] += 1
                continue
            say(f"point {p['id']}: was completed, but {problem}: running it again")
        elif status == "failed" and not retry_failed:
            counts["failed"] += 1
            continue
        todo.append(p["index"])
    return todo, counts


def outcome(directory, plan, index):
    rec = point_mod.read_point(point_mod.point_dir(directory, plan["points"][index]["id"]))
    return rec["status"] if rec else "interrupted"


class Local:
    """Up to N points at once on this machine, each point.py in its own process."""

    def __init__(self, args):
        self.concurrency, self.domain, self.running = args.concurrency, args.domain, {}

    def run(self, directory, plan, todo, progress, counts):
        pending = list(todo)
        while pending or self.running:
            while pending and len(self.running) < self.concurrency:
                i = pending.pop(0)
                self.running[i] = subprocess.Popen(
                    [sys.executable, os.path.join(point_mod.HERE, "point.py"), directory, str(i),
                     "--domain", str(self.domain), "--slots", str(self.concurrency)],
                    stdin=subprocess.DEVNULL, preexec_fn=point_mod.die_with_parent)
            for i, proc in list(self.running.items()):
                if proc.poll() is not None:
                    del self.running[i]
                    status = outcome(directory, plan, i)
                    if status in counts:
                        counts[status] += 1
                    if status != "completed":
                        rec = point_mod.read_point(point_mod.point_dir(directory, plan["points"][i]["id"]))
                        why = rec["reason"] if rec else f"point.py exited {proc.returncode} without a record (above)"
                        say(f"point {plan['points'][i]['id']}: {status}: {why}")
            progress.show(counts["completed"], counts["failed"], len(self.running))
            time.sleep(POLL_S)

    def stop(self):
        for proc in self.running.values():
            proc.send_signal(signal.SIGTERM)
        for proc in self.running.values():
            proc.wait()


def array_ranges(indices):
    """[0, 1, 2, 5, 7, 8] -> "0-2,5,7-8" (sbatch --array's syntax)."""
    out, start = [], None
    for k, i in enumerate(indices):
        if start is None:
            start = i
        if k + 1 == len(indices) or indices[k + 1] != i + 1:
            out.append(str(start) if start == i else f"{start}-{i}")
            start = None
    return ",".join(out)


class Slurm:
    """The points as one Slurm job array (sbatch --array=...%N), each task running point.py on
    the node it got; the campaign directory must be on a file system every node shares."""

    def __init__(self, args):
        self.concurrency, self.domain = args.concurrency, args.domain
        self.extra = shlex.split(args.sbatch_args or "")
        self.job = None

    @staticmethod
    def active(job):
        r = subprocess.run(["squeue", "-h", "-j", job, "-o", "%t"], capture_output=True, text=True)
        return [s for s in r.stdout.split() if s] if r.returncode == 0 else []

    def run(self, directory, plan, todo, progress, counts):
        sdir = os.path.join(directory, "slurm")
        os.makedirs(sdir, exist_ok=True)
        jobs_file = os.path.join(sdir, "jobs")
        # A runner killed while its job ran: that job goes on; wait for it rather than run twice.
        if os.path.exists(jobs_file):
            for job in open(jobs_file).read().split():
                if self.active(job):
                    say(f"Slurm job {job} of an earlier runner is still active: waiting for it")
                    self._wait(job, directory, plan, progress)
            todo, counts2 = to_run(directory, plan, False)
            counts.update(counts2)
        if not todo:
            return
        script = os.path.join(sdir, "task.sh")
        with open(script, "w") as f:
            f.write("#!/bin/bash\n# A task of the campaign's job array: the point of its task id.\n"
                    f"exec {shlex.quote(sys.executable)} {shlex.quote(os.path.join(point_mod.HERE, 'point.py'))} "
                    f"{shlex.quote(directory)} \"$SLURM_ARRAY_TASK_ID\" --domain {self.domain} --slots {self.concurrency}\n")
        os.chmod(script, 0o755)
        command = ["sbatch", "--parsable", f"--array={array_ranges(sorted(todo))}%{self.concurrency}",
                   f"--job-name=campaign-{plan['name']}", f"--output={sdir}/%A_%a.out", "--cpus-per-task=1",
                   f"--chdir={directory}", "--export=ALL", *self.extra, script]
        r = subprocess.run(command, capture_output=True, text=True,
                           env=dict(os.environ, GYROCOSIM_BIN_DIR=point_mod.bin_dir()))
        if r.returncode != 0:
            raise SystemExit(f"campaign: sbatch failed (exit {r.returncode}): {r.stderr.strip()}\n  command: {shlex.join(command)}")
        self.job = r.stdout.strip().split(";")[0]
        with open(jobs_file, "a") as f:
            f.write(self.job + "\n")
        say(f"Slurm job array {self.job}: {len(todo)} tasks, at most {self.concurrency} at once ({shlex.join(command)})")
        self._wait(self.job, directory, plan, progress)
        self.job = None

    def _wait(self, job, directory, plan, progress):
        while True:
            states = self.active(job)
            # The records only (verifying every table each second would read them all).
            recs = [point_mod.read_point(point_mod.point_dir(directory, p["id"])) for p in plan["points"]]
            statuses = [r["status"] for r in recs if r]
            progress.show(statuses.count("completed"), statuses.count("failed"), states.count("R"))
            if not states:
                return
            time.sleep(1.0)

    def stop(self):
        if self.job:
            subprocess.run(["scancel", self.job])


class Parser(argparse.ArgumentParser):
    def error(self, message):   # exit 1, the code of a usage error in every program (README)
        self.print_usage(sys.stderr)
        self.exit(1, f"{self.prog}: {message}\n")


def main(argv):
    ap = Parser(prog="deploy/campaign.sh", description="Run a campaign of scenarios.")
    ap.add_argument("campaign", nargs="?", help="the campaign file (YAML)")
    ap.add_argument("--out", help="the campaign directory (default runs/campaigns/<name>-<UTC time>)")
    ap.add_argument("--engine", choices=("local", "slurm"), default="local")
    ap.add_argument("--concurrency", type=int, default=os.cpu_count() or 1,
                    help="points at once (default: the number of cores)")
    ap.add_argument("--resume", metavar="DIR", help="go on with the campaign in DIR")
    ap.add_argument("--retry-failed", action="store_true", help="with --resume: run the failed points again")
    ap.add_argument("--domain", type=int, default=0, help="the first DDS domain of distributed points (default 0; N at once use N domains from it)")
    ap.add_argument("--sbatch-args", help="more sbatch options for the Slurm engine, e.g. '--partition=short'")
    args = ap.parse_args(argv)
    if not 1 <= args.concurrency <= 1024:
        ap.error(f"--concurrency {args.concurrency}: allowed an integer in [1, 1024]")
    if not 0 <= args.domain <= 232 - args.concurrency + 1:
        ap.error(f"--domain {args.domain}: allowed an integer in [0, {232 - args.concurrency + 1}] "
                 f"(distributed points use domains --domain .. --domain + --concurrency - 1)")
    if args.resume and args.out:
        ap.error("--out and --resume exclude each other (--resume DIR goes on in DIR)")
    if args.retry_failed and not args.resume:
        ap.error("--retry-failed needs --resume DIR")
    if not args.resume and not args.campaign:
        ap.error("a campaign file is needed (or --resume DIR)")
    if args.engine == "slurm" and not shutil.which("sbatch"):
        ap.error("--engine slurm: sbatch not found (Slurm's client commands must be on PATH)")

    directory, plan, _lock = resume(args) if args.resume else create(args)
    todo, counts = to_run(directory, plan, args.retry_failed)
    total = len(plan["points"])
    if args.resume:
        say(f"resuming {directory}: {counts['completed']} completed (verified), {counts['failed']} failed kept, "
            f"{len(todo)} to run")
    engine = Local(args) if args.engine == "local" else Slurm(args)

    def interrupted(signum, _frame):
        engine.stop()
        say(f"interrupted (signal {signum}): go on with --resume {directory}")
        sys.exit(128 + signum)
    signal.signal(signal.SIGINT, interrupted)
    signal.signal(signal.SIGTERM, interrupted)

    progress = Progress(total, counts["completed"] + counts["failed"])
    engine.run(directory, plan, todo, progress, counts)
    _, counts = to_run(directory, plan, False)
    progress.show(counts["completed"], counts["failed"], 0, final=True)
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)

    stats = report.write_all(directory, plan)
    print(report.table_text(stats))
    for f in stats["failures"]:
        print(f"  point {f['point']}: {f['status']}: {f['reason']}")
    print(f"campaign directory {directory} (campaign.csv, campaign.h5, stats.json, plots/)")
    unfinished = stats["status"]["interrupted"] + stats["status"]["pending"]
    if unfinished:
        say(f"{unfinished} points did not run to an end: go on with --resume {directory}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

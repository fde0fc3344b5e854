"""Runs a set of shaker runs (paper_set.py) to their ends, resumably: up to `jobs` cores
busy at once, each run in its own files under one folder, an ETA for the whole set.

A run's files, for id I in folder D: D/I.h5 (the result, or .partial / .checkpoint while
it is unfinished: the executables' own guarantees, docs/output.md), D/I.stdout (its
summary lines, as printed), D/I.log (its progress lines and messages). A run is
  done      when D/I.h5 exists,
  resumed   (--resume) when D/I.h5.checkpoint exists,
  restarted (--overwrite) when only a .partial without a checkpoint is left (a run killed
            before its first checkpoint: nothing to continue from),
  started   otherwise.
The same command continues a stopped set. SIGINT or SIGTERM stops every running run with
a checkpoint (each prints its summary so far) and then the set.
"""
import os
import re
import signal
import subprocess
import sys
import time

PROGRESS = re.compile(r"t = ([0-9.eE+-]+) / ([0-9.eE+-]+)")
EOS_PROGRESS = re.compile(r"point (\d+) / (\d+)|(\d+) of (\d+) points")


def files(folder, run):
    base = os.path.join(folder, run.id)
    return {"out": base + ".h5", "stdout": base + ".stdout", "log": base + ".log"}


def state(folder, run):
    out = files(folder, run)["out"]
    if os.path.exists(out):
        return "done"
    if os.path.exists(out + ".checkpoint"):
        return "resume"
    if os.path.exists(out + ".partial"):
        return "restart"
    return "start"


def command(bin_dir, folder, run, stop_at=None):
    """The run's command line as the state of its files calls for."""
    cmd = run.command(bin_dir, files(folder, run)["out"])
    s = state(folder, run)
    if s == "resume":
        cmd.append("--resume")
    elif s == "restart":
        cmd.append("--overwrite")
    if not run.eos:
        cmd += ["--checkpoint-every", "300"]
        if stop_at is not None and stop_at < run.t_end:
            cmd += ["--stop-at", f"{stop_at:g}"]
    return cmd


def progress_time(log_path):
    """The simulated time of the newest progress line in a run's log, or None."""
    try:
        with open(log_path, "rb") as f:
            f.seek(0, os.SEEK_END)
            f.seek(max(0, f.tell() - 4096))
            tail = f.read().decode(errors="replace")
    except OSError:
        return None
    found = PROGRESS.findall(tail)
    return float(found[-1][0]) if found else None


class Tracker:
    """Each running run's rate (simulated time per wall second, from its progress lines),
    for the set's ETA."""

    def __init__(self):
        self.first = {}   # id -> (wall, t) of the first progress line seen in this invocation
        self.rate = {}    # engine -> core-seconds per time unit measured in this invocation

    def observe(self, run, log_path):
        t = progress_time(log_path)
        if t is None:
            return t
        now = time.monotonic()
        if run.id not in self.first:
            self.first[run.id] = (now, t)
        else:
            wall0, t0 = self.first[run.id]
            if t > t0 and now - wall0 > 30:
                self.rate[run.id] = (now - wall0) / (t - t0) * run.cores
        return t

    def remaining_core_seconds(self, run, reached, nominal):
        per_time = self.rate.get(run.id, nominal[run.engine] * run.particles / 153600 if run.particles else 0)
        return max(0.0, run.t_end - (reached or 0.0)) * per_time


def eta_line(runs, folder, tracker, jobs, nominal, running):
    left = 0.0
    unknown = []
    done = 0
    for r in runs:
        s = state(folder, r)
        if s == "done":
            done += 1
            continue
        if r.eos:
            unknown.append(r.id)
            continue
        reached = tracker.observe(r, files(folder, r)["log"]) if r.id in running else None
        left += tracker.remaining_core_seconds(r, reached, nominal)
    hours = left / max(1, jobs) / 3600
    text = f"paper: {done} of {len(runs)} runs done, {len(running)} running; ETA of the scene runs {hours:.1f} h at {jobs} cores"
    if unknown:
        text += f" (sweeps not counted: {', '.join(unknown)})"
    return text


def run_all(runs, folder, bin_dir, jobs, nominal, stop_at=None, echo=print, poll=5.0):
    """Runs every unfinished run, at most `jobs` cores at once; returns 0 when all ended
    (completed or stopped at stop_at), 130 if stopped by a signal, 1 if any run failed."""
    os.makedirs(folder, exist_ok=True)
    stopping = {"signal": False}
    children = {}

    def on_signal(signum, frame):
        stopping["signal"] = True
        for p, _ in children.values():
            if p.poll() is None:
                p.send_signal(signal.SIGINT)

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    tracker = Tracker()
    pending = [r for r in runs if state(folder, r) != "done"]
    failed = []
    last_eta = 0.0
    try:
        while pending or children:
            busy = sum(r.cores for _, r in children.values())
            while not stopping["signal"] and pending:
                # In the set's order; a run too wide for the free cores waits for them
                # (never starved: it starts once the runs before it end).
                r = pending[0]
                if busy and busy + r.cores > jobs:
                    break
                pending.pop(0)
                f = files(folder, r)
                how = state(folder, r)
                cmd = command(bin_dir, folder, r, stop_at)
                with open(f["log"], "a") as log:
                    log.write("$ " + " ".join(cmd) + "\n")
                stdout = open(f["stdout"], "w")
                log = open(f["log"], "a")
                p = subprocess.Popen(cmd, stdout=stdout, stderr=log, start_new_session=True)
                stdout.close(), log.close()
                children[r.id] = (p, r)
                busy += r.cores
                echo(f"paper: {r.id}: {how} ({' '.join(cmd[1:])})")
            if stopping["signal"] and pending:
                pending.clear()
            for rid, (p, r) in list(children.items()):
                code = p.poll()
                if code is None:
                    continue
                del children[rid]
                if code == 0:
                    echo(f"paper: {rid}: completed")
                elif code == 130:
                    echo(f"paper: {rid}: stopped (continue with the same command)")
                else:
                    failed.append(rid)
                    echo(f"paper: {rid}: failed with exit status {code} (see {files(folder, r)['log']})")
            if children and time.monotonic() - last_eta > 60:
                last_eta = time.monotonic()
                echo(eta_line(runs, folder, tracker, jobs, nominal, children))
            if children:
                time.sleep(poll)
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    if stopping["signal"]:
        return 130
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit("paper_runner.py is used by tools/paper")

"""tools/paper: the paper's runs (Argentina, Clerc & Soto, PRL 89, 044301) at the paper's
size with both engines, and the report held against the paper (docs/paper.md).

  tools/paper [--jobs J] [--dir D] [--only FIG|ID,...] [--stop-at T] run the set (or continue it)
  tools/paper --quick [--dir D]                                     the pipeline at t_end = 100, in minutes
  tools/paper --list                                                the runs and their state
  tools/paper --record [--dir D] [--report R]                       records, CSV, tables and pictures only
  tools/paper --check [--report R]                                  R/results.csv and the tables match R/runs/

Running: every run of paper_set.py that has not completed, up to J cores at once (DEM
runs take 2 threads, sweeps --jobs J), the same command continuing a stopped set (each
run from its checkpoint); SIGINT stops every run with a checkpoint. `--stop-at T` stops
every scene run at simulated time T (continued later by the same command without it).
After running, and with --record: each run that completed or stopped gets its record
R/runs/<id>.txt (its command, how it ended, its summary, the figures read from its file),
its picture R/figures/<id>.png, and R/results.csv and the tables of R/../paper.md are
made again from the records.

Defaults: --dir results/paper (the runs' HDF5 files: large, never in the repository),
--report docs/paper (full set) or DIR/report (--quick), --jobs all cores.
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_report  # noqa: E402
import paper_runner  # noqa: E402
import paper_set  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def parse(argv):
    p = argparse.ArgumentParser(prog="tools/paper", description=__doc__.split("\n\n")[0])
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="cores kept busy (default: all)")
    p.add_argument("--dir", help="where the runs' files go (default results/paper, or results/paper-quick)")
    p.add_argument("--report", help="where records, results.csv and pictures go")
    p.add_argument("--quick", action="store_true", help="every figure at t_end = 100 and a toy sweep")
    p.add_argument("--only", help="comma-separated figures (fig3, fig4, dense, fig5, lever, spinodal) or run ids (--list)")
    p.add_argument("--ed-seeds", type=int, default=2, help="event-driven seeds of Figs. 3 and 4 (default 2)")
    p.add_argument("--dem-seeds", type=int, default=1, help="DEM seeds of Figs. 3, 4 and dense nucleation (default 1)")
    p.add_argument("--dense-seeds", type=int, default=1, help="event-driven seeds of each density of the dense scan (default 1)")
    p.add_argument("--stop-at", type=float, help="stop every scene run at this simulated time")
    p.add_argument("--list", action="store_true", help="list the runs and their state")
    p.add_argument("--record", action="store_true", help="records, CSV, tables and pictures only; run nothing")
    p.add_argument("--check", action="store_true", help="check results.csv and the tables against the records")
    p.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"), help="the executables (default build/bin)")
    a = p.parse_args(argv)
    for name in ("jobs", "ed_seeds", "dem_seeds", "dense_seeds"):
        if getattr(a, name) < (1 if name == "jobs" else 0):
            p.error(f"--{name.replace('_', '-')} {getattr(a, name)} must be at least {1 if name == 'jobs' else 0}")
    if a.stop_at is not None and not (a.stop_at > 0 and a.stop_at < float("inf")):
        p.error(f"--stop-at {a.stop_at} must be a positive time")
    a.dir = a.dir or os.path.join(ROOT, "results", "paper-quick" if a.quick else "paper")
    a.report = a.report or (os.path.join(a.dir, "report") if a.quick else os.path.join(ROOT, "docs", "paper"))
    a.only = set(a.only.split(",")) if a.only else None
    if a.only is not None:
        known = {"fig3", "fig4", "dense", "fig5", "lever", "spinodal"} | {r.id for r in the_set(a, every=True)}
        if a.only - known:
            p.error(f"--only {','.join(sorted(a.only - known))}: neither a figure (fig3, fig4, dense, fig5, lever, spinodal) "
                    "nor a run of the set (tools/paper --list)")
    return a


def the_set(a, every=False):
    runs = paper_set.paper_set(a.jobs, a.quick, a.ed_seeds, a.dem_seeds, a.dense_seeds)
    return [r for r in runs if every or a.only is None or r.figure in a.only or r.id in a.only]


def ended(a, run):
    """How a run's files say it ended: 'completed', 'stopped at t = T', or None."""
    f = paper_runner.files(a.dir, run)
    if os.path.exists(f["out"]):
        return "completed"
    if paper_runner.state(a.dir, run) == "resume" and os.path.exists(f["stdout"]):
        with open(f["stdout"]) as s:
            for line in s:
                if line.startswith("simulated time: "):
                    return f"stopped at t = {line.split(': ', 1)[1].strip()}"
    return None


def summary_lines(a, run):
    """The summary as the run printed it, or for a completed run whose printout is gone,
    as its file stores it."""
    f = paper_runner.files(a.dir, run)
    if os.path.exists(f["stdout"]) and os.path.getsize(f["stdout"]) > 0:
        with open(f["stdout"]) as s:
            return [line.rstrip("\n") for line in s if not line.startswith("output: ")]
    import h5py
    with h5py.File(f["out"], "r") as h:
        return [f"{k}: {v.decode() if isinstance(v, bytes) else v}" for k, v in h["/summary"].attrs.items()]


def shown_command(a, run):
    """The command as a user types it from the repository's root."""
    out = os.path.abspath(paper_runner.files(a.dir, run)["out"])
    if out.startswith(ROOT + os.sep):
        out = os.path.relpath(out, ROOT)
    return " ".join(["build/bin/" + run.program, *run.flags, "--out", out])


def record(a, runs):
    """Writes the record and picture of every run that ended, then the CSV and tables."""
    runs_dir, fig_dir = os.path.join(a.report, "runs"), os.path.join(a.report, "figures")
    os.makedirs(runs_dir, exist_ok=True)
    os.makedirs(fig_dir, exist_ok=True)
    for run in runs:
        end = ended(a, run)
        if end is None:
            continue
        f = paper_runner.files(a.dir, run)
        h5 = f["out"] if end == "completed" else f["out"] + ".partial"
        lines = [f"# {run.id}: {run.program}, engine {run.engine}" + (f", seed {run.seed}" if not run.eos else ""),
                 f"command: {shown_command(a, run)}", f"end: {end}"]
        lines += summary_lines(a, run)
        if not run.eos and os.path.exists(h5):
            lines.append("# from the run's file (tools/paper)")
            lines += paper_report.derive(h5)
            picture = os.path.join(fig_dir, run.id + ".png")
            env = dict(os.environ, HDF5_USE_FILE_LOCKING="FALSE")
            subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot.py"), h5, picture], env=env,
                           stdout=subprocess.DEVNULL, check=False)
        elif run.eos and end == "completed":
            lines.append("# from the run's file (tools/paper)")
            lines += paper_report.derive_sweep(f["out"])
            subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot.py"), f["out"],
                            os.path.join(fig_dir, run.id + ".png")], stdout=subprocess.DEVNULL, check=False)
        with open(os.path.join(runs_dir, run.id + ".txt"), "w") as out:
            out.write("\n".join(lines) + "\n")
    write_report(a.report)


def report_document(report):
    """The report's page: docs/paper.md beside docs/paper/, or REPORT/paper.md."""
    beside = os.path.join(os.path.dirname(os.path.abspath(report)), os.path.basename(report) + ".md")
    return beside if os.path.exists(beside) else os.path.join(report, "paper.md")


def generated(report):
    records = paper_report.read_records(os.path.join(report, "runs"))
    return paper_report.csv_text(paper_report.results_rows(records)), paper_report.tables(records)


def write_report(report):
    csv, tables = generated(report)
    with open(os.path.join(report, "results.csv"), "w") as f:
        f.write(csv)
    doc = report_document(report)
    if os.path.exists(doc):
        with open(doc) as f:
            text = f.read()
        with open(doc, "w") as f:
            f.write(paper_report.fill(text, tables))
    else:
        with open(doc, "w") as f:
            f.write("# The paper's runs (generated by tools/paper)\n\n" +
                    "\n\n".join(f"<!-- paper:{k} -->\n{v}\n<!-- /paper:{k} -->" for k, v in tables.items()) + "\n")


def check(report):
    """0 if results.csv and the report's tables are what the records give, else 1."""
    csv, tables = generated(report)
    problems = []
    path = os.path.join(report, "results.csv")
    if not os.path.exists(path) or open(path).read() != csv:
        problems.append(f"{path} differs from what the records under {report}/runs give (tools/paper --record)")
    doc = report_document(report)
    if os.path.exists(doc):
        text = open(doc).read()
        if paper_report.fill(text, tables) != text:
            problems.append(f"{doc}: a generated table differs from the records (tools/paper --record)")
    for p in problems:
        print("paper: " + p, file=sys.stderr)
    if not problems:
        print(f"paper: {path} and the tables of {doc} match the {len(paper_report.read_records(os.path.join(report, 'runs')))} records")
    return 1 if problems else 0


def main(argv):
    a = parse(argv)
    if a.check:
        return check(a.report)
    runs = the_set(a)
    if a.list:
        for r in runs:
            print(f"{r.id:28s} {paper_runner.state(a.dir, r):8s} {ended(a, r) or '':28s} {shown_command(a, r)}")
        return 0
    code = 0
    if not a.record:
        missing = sorted({r.program for r in runs if not os.path.exists(os.path.join(a.bin, r.program))})
        if missing:
            print(f"paper: {', '.join(missing)} not found in {a.bin} (tools/bootstrap builds them)", file=sys.stderr)
            return 1
        code = paper_runner.run_all(runs, a.dir, a.bin, a.jobs, paper_set.NOMINAL_CORE_SECONDS_PER_TIME,
                                    stop_at=a.stop_at, echo=lambda s: print(s, flush=True))
    record(a, runs)
    print(f"paper: records in {os.path.join(a.report, 'runs')}, results in {os.path.join(a.report, 'results.csv')}")
    return code


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

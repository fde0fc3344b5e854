"""tools/bench_scenes.py BIN OUT.json [--quick] [--rounds K]: the speed targets that are figures of the
programs a user runs (bench/README.md, "The speed targets"), in one JSON report:

- the paper's Fig. 3 box (`shaker-bubble --preset paper`, N = 153600) from its start:
  the event-driven engine on one core, the DEM at its 1% setting (matched contacts,
  t_c = 0.08, 5 steps per contact) on one thread and on two; wall seconds per time unit;
- `shaker-box --n 15360 --lx 1024 --ly 100 --t-end 300 --t-equil 200` on two threads
  against one, in pairs.

Each figure is the program's own "wall seconds per time unit" (its summary). The sides of
every ratio alternate within a round, so that a slow stretch of a shared machine falls on
both; one-thread runs are pinned to one core. --rounds: rounds of every run (default 3);
--quick: short spans, one round (seconds).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import h5py

DEM_1PCT = ["--contact-law", "matched", "--tc", "0.08", "--steps-per-contact", "5"]


def wall_per_time_unit(cmd, threads):
    """Runs cmd (stdout discarded) and returns the wall seconds per time unit it reports."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "run.h5")
        pin = (lambda: os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})) if threads == 1 else None
        subprocess.run(cmd + ["--out", out], stdout=subprocess.DEVNULL, check=True, preexec_fn=pin)
        with h5py.File(out, "r") as f:
            return float(f["/summary"].attrs["wall seconds per time unit"])


def main(argv):
    p = argparse.ArgumentParser(prog="tools/bench_scenes.py", description=__doc__.split("\n\n")[0])
    p.add_argument("bin", help="the executables' folder (build/bin)")
    p.add_argument("out", help="the JSON report to write")
    p.add_argument("--quick", action="store_true", help="short spans, one round")
    p.add_argument("--rounds", type=int, help="rounds of every run (default 3, 1 with --quick)")
    a = p.parse_args(argv[1:])
    if a.rounds is not None and a.rounds < 1:
        p.error(f"--rounds {a.rounds} must be at least 1")
    bin_dir, out, quick = a.bin, a.out, a.quick
    rounds = a.rounds or (1 if quick else 3)
    ed_span, dem_span, box_span = (20, 10, (40, 20)) if quick else (1500, 300, (300, 200))
    bubble = [os.path.join(bin_dir, "shaker-bubble"), "--preset", "paper"]
    box = [os.path.join(bin_dir, "shaker-box"), "--n", "15360", "--lx", "1024", "--ly", "100",
           "--t-end", f"{box_span[0]:g}", "--t-equil", f"{box_span[1]:g}"]

    def span(t):
        return ["--t-end", f"{t:g}", "--t-equil", f"{t / 2:g}"]

    runs = {"ed": [], "dem1": [], "dem2": [], "box1": [], "box2": []}
    for r in range(rounds):
        print(f"# round {r + 1} of {rounds}", flush=True)
        runs["ed"].append(wall_per_time_unit(bubble + ["--engine", "ed"] + span(ed_span), 1))
        for threads in ((1, 2) if r % 2 == 0 else (2, 1)):
            runs[f"dem{threads}"].append(wall_per_time_unit(
                bubble + ["--engine", "dem", *DEM_1PCT, "--threads", str(threads)] + span(dem_span), threads))
            runs[f"box{threads}"].append(wall_per_time_unit(box + ["--threads", str(threads)], threads))
    ed = sorted(runs["ed"])[len(runs["ed"]) // 2]
    results = {
        "paper_box_ed_seconds_per_time_unit": ed,
        "paper_box_dem_1pct_seconds_per_time_unit": {"1": sorted(runs["dem1"])[rounds // 2],
                                                      "2": sorted(runs["dem2"])[rounds // 2]},
        # Per core: the DEM's wall time on k threads times k, over the event-driven engine's.
        "paper_box_dem_1pct_per_core_over_ed": {"1": sorted(runs["dem1"])[rounds // 2] / ed,
                                                 "2": 2 * sorted(runs["dem2"])[rounds // 2] / ed},
        "box_15360_two_threads_over_one": [a / b for a, b in zip(runs["box1"], runs["box2"])],
        "runs": runs,
    }
    parameters = {"ed_span": ed_span, "dem_span": dem_span, "dem_flags": DEM_1PCT, "box_command": box[1:],
                  "rounds": rounds}
    doc = {"bench": "scenes", "machine": {}, "parameters": parameters, "results": results}
    with open(out + ".partial", "w") as f:
        json.dump(doc, f, indent=1)
    os.replace(out + ".partial", out)
    print(f"paper box, event-driven: {ed:.4g} s per time unit")
    for k in ("1", "2"):
        print(f"paper box, DEM at the 1% setting, {k} thread(s): "
              f"{results['paper_box_dem_1pct_seconds_per_time_unit'][k]:.4g} s per time unit, "
              f"{results['paper_box_dem_1pct_per_core_over_ed'][k]:.2f}x the event-driven engine per core")
    print("shaker-box N = 15360, 2 threads / 1: " +
          ", ".join(f"{x:.2f}" for x in results["box_15360_two_threads_over_one"]))


if __name__ == "__main__":
    main(sys.argv)

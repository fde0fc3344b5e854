#!/usr/bin/python3
"""What accuracy costs where the physics is decided: the van der Waals loop of the narrow
box at one q, measured by the event-driven engine (hard disks) and by the DEM at several
contact times t_c. For each engine and t_c: the loop's top and bottom (p_xx at the
spinodals), its relative depth, the spinodal densities, each with its bootstrap error
over the seeds, and the CPU seconds the sweep took; the DEM's deviation from the
event-driven values in standard errors. Draws the depth and the extremes against t_c
with the hard-disk values at t_c = 0.

Usage: /usr/bin/python3 tools/eos_accuracy.py BIN_DIR OUT_DIR [--tc 0.04 0.02] [--q 0.007]
         [--ly 100] [--lx 20] [--n0 0.05 ... 0.25] [--degree 4] [--seeds 4] [--collisions 10000]
         [--jobs J]
       (each sweep OUT_DIR/accuracy-<engine>[-tc<t_c>].h5 is kept, and reused when it is
        already there; the table goes to stdout and OUT_DIR/accuracy.txt, the figure to
        OUT_DIR/accuracy.png)
"""
import argparse
import os
import subprocess
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

QUANTITIES = ["loop_top", "loop_bottom", "loop_depth", "spinodal_low", "spinodal_high"]


def sweep(args, engine, tc, out):
    if os.path.exists(out):
        return
    cmd = [os.path.join(args.bin_dir, "shaker-eos"), "--engine", engine, "--lx", f"{args.lx:g}",
           "--ly", f"{args.ly:g}", "--q", f"{args.q:g}", "--seeds", str(args.seeds),
           "--collisions", f"{args.collisions:g}", "--transient", f"{args.transient:g}",
           "--block", f"{args.block:g}", "--degree", str(args.degree), "--jobs", str(args.jobs), "--quiet",
           "--out", out,
           "--n0"] + [f"{n:g}" for n in args.n0]
    if tc is not None:
        cmd += ["--tc", f"{tc:g}"]
    print("eos_accuracy:", " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def measure(path):
    with h5py.File(path) as f:
        a = f["analysis/q0"].attrs
        cpu = float(np.sum(f["points/wall_seconds"][:]))
        if not a["loop"]:
            return None, cpu
        return {k: (float(a[k]), float(a[k + "_error"])) for k in QUANTITIES}, cpu


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bin_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--tc", type=float, nargs="+", default=[0.04, 0.02])
    parser.add_argument("--q", type=float, default=0.007)
    parser.add_argument("--ly", type=float, default=100)
    parser.add_argument("--lx", type=float, default=20)
    # The loop at q = 0.007, Ly = 100 runs from its top near n0 = 0.09 to its bottom near
    # 0.17: the window must reach past both on either side for the fit to place them.
    parser.add_argument("--n0", type=float, nargs="+", default=[0.05 + 0.025 * k for k in range(9)])
    parser.add_argument("--degree", type=int, default=4, help="of the fit (shaker-eos --degree)")
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--collisions", type=float, default=10000)
    parser.add_argument("--transient", type=float, default=500)
    parser.add_argument("--block", type=float, default=1000)
    parser.add_argument("--jobs", type=int, default=0)
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    runs = [("ed", None)] + [("dem", tc) for tc in args.tc]
    results = []
    for engine, tc in runs:
        out = os.path.join(args.out_dir, f"accuracy-{engine}" + (f"-tc{tc:g}" if tc is not None else "") + ".h5")
        sweep(args, engine, tc, out)
        results.append((engine, tc) + measure(out))
    reference = results[0][2]
    lines = [f"the loop at q = {args.q:g}, Ly = {args.ly:g}, Lx = {args.lx:g}, {args.seeds} seeds, "
             f"{args.collisions:g} collisions per disk"]
    lines.append("engine  t_c  " + "  ".join(QUANTITIES) + "  CPU s  (DEM - ED in standard errors)")
    for engine, tc, m, cpu in results:
        label = f"{engine}  {tc:g}" if tc is not None else f"{engine}  0"
        if m is None:
            lines.append(f"{label}  no loop  {cpu:.0f}")
            continue
        cells = [f"{m[k][0]:.5g} +- {m[k][1]:.2g}" for k in QUANTITIES]
        dev = ""
        if reference is not None and engine != "ed":
            dev = "  (" + ", ".join(f"{(m[k][0] - reference[k][0]) / np.hypot(m[k][1], reference[k][1]):+.1f}"
                                    for k in QUANTITIES) + ")"
        lines.append(f"{label}  " + "  ".join(cells) + f"  {cpu:.0f}{dev}")
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(args.out_dir, "accuracy.txt"), "w") as t:
        t.write(text + "\n")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for engine, tc, m, cpu in results:
        if m is None:
            continue
        x = 0 if tc is None else tc
        style = dict(fmt="s", color="k") if tc is None else dict(fmt="o", color="C0")
        axes[0].errorbar([x], [m["loop_depth"][0]], yerr=[m["loop_depth"][1]], **style)
        for k, c in (("loop_top", "C1"), ("loop_bottom", "C2")):
            axes[1].errorbar([x], [m[k][0]], yerr=[m[k][1]], fmt="s" if tc is None else "o", color=c,
                             label=k if tc == args.tc[0] else None)
    axes[0].set(xlabel="t_c (0: event-driven hard disks)", ylabel="(top - bottom) / top", title="loop depth")
    axes[1].set(xlabel="t_c (0: event-driven hard disks)", ylabel="p_xx", title="loop extremes")
    axes[1].legend()
    fig.suptitle(lines[0], fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out_dir, "accuracy.png"), dpi=110)


if __name__ == "__main__":
    main()

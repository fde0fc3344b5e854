#!/usr/bin/python3
"""The critical point of the narrow box against its height Ly. At each Ly: shaker-eos's
fast preset (event-driven) with the preset's q scaled by (Ly_fast / Ly)^2, the
dilute-limit scaling of the control parameter q (n0 Ly)^2, to bracket the critical q
(the last q without a loop below the first with one); then a second sweep with five q
across that bracket, whose critical point is the one reported. Prints per Ly the
critical q and n0 and the scaling variable q_c (n0_c Ly)^2 with their errors, and the
exponent of q_c ~ Ly^-a, and draws them. If the dilute scaling held, q_c (n0_c Ly)^2
would be the same at every Ly and a = 2.

Usage: /usr/bin/python3 tools/eos_scaling.py BIN_DIR OUT_DIR [--ly 20 30 50] [--jobs J]
         [--with LY=SWEEP.h5 ...]
       (each sweep OUT_DIR/eos-ly<Ly>[-refined].h5 is kept, and reused when it is
        already there; --with adds a finished sweep, e.g. the paper preset's at Ly = 100,
        as it is; the table goes to stdout and OUT_DIR/eos-scaling.txt, the figure to
        OUT_DIR/eos-scaling.png)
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

# shaker-eos --preset fast: Ly = 50 and these q (scenarios/eos/main.cpp).
FAST_LY = 50
FAST_Q = [0.006, 0.009, 0.0128, 0.018, 0.023, 0.028]


def run(args, ly, q, out):
    if os.path.exists(out):
        return
    cmd = [os.path.join(args.bin_dir, "shaker-eos"), "--preset", "fast", "--ly", f"{ly:g}", "--quiet",
           "--jobs", str(args.jobs), "--out", out, "--q"] + [f"{v:.6g}" for v in q]
    print("eos_scaling:", " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


def loop_bracket(path):
    """(last q without a loop, first q with one) of a sweep, or None."""
    with h5py.File(path) as f:
        a = sorted((float(g.attrs["q"]), bool(g.attrs["loop"])) for g in f["analysis"].values() if "loop" in g.attrs)
    for (q0, l0), (q1, l1) in zip(a, a[1:]):
        if l1 and not l0:
            return q0, q1
    return None


def critical_row(args, path, ly):
    """The critical point of a sweep, from `shaker-eos --report` (the current analysis,
    whatever version wrote the file)."""
    report = subprocess.run([os.path.join(args.bin_dir, "shaker-eos"), "--report", path], check=True,
                            capture_output=True, text=True).stdout
    found = dict(line.split(": ", 1) for line in report.splitlines() if line.startswith("critical "))
    if "critical q" not in found:
        print(f"Ly {ly:g}: {path} does not bracket the critical point", file=sys.stderr)
        return None
    (qc, qe), (nc, ne) = (tuple(float(v) for v in found[k].split("+-")) for k in ("critical q", "critical n0"))
    with h5py.File(path) as f:
        wall = float(np.sum(f["points/wall_seconds"][:]))
    x = qc * (nc * ly) ** 2
    xe = x * np.hypot(qe / qc, 2 * ne / nc)
    return (ly, qc, qe, nc, ne, x, xe, wall)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bin_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--ly", type=float, nargs="+", default=[20, 30, 50])
    parser.add_argument("--jobs", type=int, default=0)
    parser.add_argument("--with", dest="extra", nargs="+", default=[], metavar="LY=SWEEP.h5")
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    rows = []
    for ly in args.ly:
        coarse = os.path.join(args.out_dir, f"eos-ly{ly:g}.h5")
        run(args, ly, [v * (FAST_LY / ly) ** 2 for v in FAST_Q], coarse)
        bracket = loop_bracket(coarse)
        if bracket is None:
            print(f"Ly {ly:g}: the scaled q do not bracket the critical point", file=sys.stderr)
            continue
        refined = os.path.join(args.out_dir, f"eos-ly{ly:g}-refined.h5")
        run(args, ly, list(np.linspace(bracket[0], bracket[1], 5)), refined)
        row = critical_row(args, refined, ly)
        if row:
            rows.append(row)
    for given in args.extra:
        ly, path = given.split("=", 1)
        row = critical_row(args, path, float(ly))
        if row:
            rows.append(row)
    rows.sort()
    lines = ["Ly  critical q  critical n0  q_c (n0_c Ly)^2  CPU seconds (of the sweep it comes from)"]
    for ly, qc, qe, nc, ne, x, xe, wall in rows:
        lines.append(f"{ly:g}  {qc:.4g} +- {qe:.2g}  {nc:.4g} +- {ne:.2g}  {x:.4g} +- {xe:.2g}  {wall:.0f}")
    if len(rows) >= 2:
        ly = np.array([r[0] for r in rows])
        qc = np.array([r[1] for r in rows])
        qe = np.array([r[2] for r in rows])
        # q_c ~ Ly^-a: a weighted line in log-log.
        w = (qc / qe) ** 2
        slope, _ = np.polyfit(np.log(ly), np.log(qc), 1, w=np.sqrt(w))
        lines.append(f"q_c ~ Ly^{slope:.3f} (dilute-limit scaling at fixed n0_c: Ly^-2)")
    text = "\n".join(lines)
    print(text)
    with open(os.path.join(args.out_dir, "eos-scaling.txt"), "w") as t:
        t.write(text + "\n")
    if rows:
        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
        ly = [r[0] for r in rows]
        a.errorbar(ly, [r[1] for r in rows], yerr=[r[2] for r in rows], fmt="o-")
        a.set(xscale="log", yscale="log", xlabel="Ly", ylabel="critical q", title="critical q against Ly")
        b.errorbar(ly, [r[5] for r in rows], yerr=[r[6] for r in rows], fmt="s-", label="q_c (n0_c Ly)^2")
        b.errorbar(ly, [r[3] for r in rows], yerr=[r[4] for r in rows], fmt="o--", label="n0_c")
        b.set(xscale="log", xlabel="Ly", title="the scaling variable and n0_c")
        b.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(args.out_dir, "eos-scaling.png"), dpi=110)


if __name__ == "__main__":
    main()

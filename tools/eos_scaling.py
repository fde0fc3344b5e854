#!/usr/bin/python3
"""The critical point of the narrow box against its height Ly: runs shaker-eos's fast
preset (event-driven) at each Ly with the preset's q scaled by (Ly_fast / Ly)^2, the
dilute-limit scaling of the control parameter q (n0 Ly)^2, then prints per Ly the
critical q and n0 and the scaling variable q_c (n0_c Ly)^2 with their errors, and draws
them. If the scaling held exactly, q_c (n0_c Ly)^2 would be the same at every Ly.

Usage: /usr/bin/python3 tools/eos_scaling.py BIN_DIR OUT_DIR [--ly 20 30 50] [--jobs J]
       (each sweep OUT_DIR/eos-ly<Ly>.h5 is kept, and reused when it is already there;
        the table goes to stdout and OUT_DIR/eos-scaling.txt, the figure to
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


def estimate(summary, name):
    value, error = (float(v) for v in str(summary[name].decode() if isinstance(summary[name], bytes)
                                          else summary[name]).split("+-"))
    return value, error


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bin_dir")
    parser.add_argument("out_dir")
    parser.add_argument("--ly", type=float, nargs="+", default=[20, 30, 50])
    parser.add_argument("--jobs", type=int, default=0)
    args = parser.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    rows = []
    for ly in args.ly:
        out = os.path.join(args.out_dir, f"eos-ly{ly:g}.h5")
        q = [v * (FAST_LY / ly) ** 2 for v in FAST_Q]
        if not os.path.exists(out):
            cmd = [os.path.join(args.bin_dir, "shaker-eos"), "--preset", "fast", "--ly", f"{ly:g}", "--quiet",
                   "--jobs", str(args.jobs), "--out", out, "--q"] + [f"{v:.6g}" for v in q]
            print("eos_scaling:", " ".join(cmd), file=sys.stderr)
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        with h5py.File(out) as f:
            s = f["summary"].attrs
            if "critical q" not in s:
                print(f"Ly {ly:g}: the critical point is not bracketed by q = {q}", file=sys.stderr)
                continue
            (qc, qe), (nc, ne) = estimate(s, "critical q"), estimate(s, "critical n0")
            wall = float(np.sum(f["points/wall_seconds"][:]))
        x = qc * (nc * ly) ** 2
        xe = x * np.hypot(qe / qc, 2 * ne / nc)
        rows.append((ly, qc, qe, nc, ne, x, xe, wall))
    lines = ["Ly  critical q  critical n0  q_c (n0_c Ly)^2  CPU seconds"]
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

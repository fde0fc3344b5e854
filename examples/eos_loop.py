"""A small equation-of-state sweep of the tall narrow box, its p_xx(n0) drawn with the
seeds' errors, one curve per q, and the report's verdict on a van der Waals loop.

    PYTHONPATH=build/python /usr/bin/python3 examples/eos_loop.py [--quick] [--out eos.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import shaker  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--quick", action="store_true", help="a toy sweep (a test)")
parser.add_argument("--out", default="eos.png")
args = parser.parse_args()

if args.quick:
    sweep = shaker.eos.sweep(engine="ed", lx=20, ly=30, q=[0.0, 0.03], n0=[0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35],
                             seeds=2, transient=50, collisions=300, block=100, pxx_error=0)
else:
    sweep = shaker.eos.sweep(preset="fast")  # Ly = 50, 6 q, 16 densities, 3 seeds: minutes on 2 cores
figure, axes = plt.subplots(figsize=(6, 4))
for a in sweep.analysis:
    n0, pxx, error = sweep.curve(a["q"])
    axes.errorbar(n0, pxx, yerr=error, marker="o", capsize=2, label=f"q = {a['q']:g}")
    verdict = a.get("not_analysed") or ("a loop" if a.get("loop") else "no loop")
    print(f"q {a['q']:g}: {verdict}")
axes.set(xlabel="n0", ylabel="p_xx", title="the tall box's equation of state")
axes.legend()
figure.savefig(args.out, dpi=80)
print(f"critical point: {sweep.summary.get('critical point', '-')}; picture: {args.out}")

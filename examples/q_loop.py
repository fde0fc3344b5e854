"""A loop over the dissipation q: the tall narrow box's temperature, pressure and
collision rate, one run per q, printed as a table (the start of an equation-of-state
study; shaker-eos does the whole sweep with errors).

    PYTHONPATH=build/python /usr/bin/python3 examples/q_loop.py [--quick]
"""
import argparse

import shaker

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--quick", action="store_true", help="short runs (a test)")
args = parser.parse_args()

t_end = 300 if args.quick else 5000
print(f"{'q':>6} {'T':>8} {'p_xx':>9} {'collision rate':>15}")
for q in (0.0, 0.01, 0.02, 0.04):
    s = shaker.Simulation(engine="ed", lx=20, ly=100, n0=0.15, q=q, t_end=t_end, t_equil=t_end / 5, seed=1).run()
    print(f"{q:6.3f} {s['mean temperature']:8.4f} {s['pxx']:9.5f} {s['collision rate per particle']:15.4f}")

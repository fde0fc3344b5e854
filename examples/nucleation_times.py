"""A loop over the dissipation q that collects the bubble's nucleation time in the fast
bubble box, one seed per q: the stronger the dissipation, the deeper the gas sits in its
metastable band and the sooner a bubble opens.

    PYTHONPATH=build/python /usr/bin/python3 examples/nucleation_times.py [--quick]
"""
import argparse

import shaker

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--quick", action="store_true", help="a small box and short runs (a test)")
args = parser.parse_args()

lx, t_end = (600, 1500) if args.quick else (1800, 4000)
print(f"{'q':>6} {'nucleation time':>16} {'bubbles':>8} {'bubble density':>15}")
for q in (0.04, 0.05, 0.06):
    run = shaker.scenes.bubble(preset="fast", engine="ed", lx=lx, t_end=t_end, q=q, seed=1)
    s = run.summary
    waited = s["nucleation time"]
    print(f"{q:6.3f} {waited if isinstance(waited, str) else f'{waited:g}':>16} {s['bubbles']:8g} "
          f"{s['bubble density'] if isinstance(s['bubble density'], str) else round(s['bubble density'], 4)!s:>15}")

"""Steps a phase scene's run (coarsening, or a bubble) and redraws rho(x, t) as it grows,
then saves the picture.

    PYTHONPATH=build/python /usr/bin/python3 examples/density_movie.py [--scene bubble] [--quick] [--out rho.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import shaker  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--quick", action="store_true", help="a small box and a short run (a test)")
parser.add_argument("--out", default="rho.png")
parser.add_argument("--scene", default="coarsening", choices=["coarsening", "bubble", "dense-nucleation", "tilted"])
args = parser.parse_args()

lx, t_end = (400, 600) if args.quick else (2000, 4000)
sim = shaker.Simulation(args.scene, preset="fast", engine="ed", lx=lx, t_end=t_end, seed=1)
figure, axes = plt.subplots(figsize=(8, 4))
for s in sim.run_in_steps(range(t_end // 10, t_end + 1, t_end // 10)):
    times, x, rho = s.rho_xt()
    axes.clear()
    axes.pcolormesh(x, times, rho, shading="nearest", cmap="viridis")
    axes.set(xlabel="x", ylabel="t", title=f"rho(x, t) up to t = {s.time:g}: {s.collisions} collisions")
    figure.savefig(args.out, dpi=80)  # a notebook would redraw here instead
summary = sim.summary()
print(f"bubbles: {summary['bubbles']:g}, bubble density {summary['bubble density']:.3g}, "
      f"dense density {summary['dense density']:.3g}; picture: {args.out}")

"""A steady gas heated at once and watched as it cools back: a run driven to its steady
state gives its disks, velocities scaled up, to a second run (``initial_state=``) that
keeps only the temperature observer (``observers=``) while it relaxes; the relaxation
time is read off the curve and drawn.

    PYTHONPATH=build/python /usr/bin/python3 examples/heat_pulse.py [--quick] [--heat 3] [--out heat.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import shaker  # noqa: E402

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--quick", action="store_true", help="a small box and short runs (a test)")
parser.add_argument("--heat", type=float, default=3.0, help="the temperature's factor at the pulse")
parser.add_argument("--out", default="heat.png", help="the picture")
args = parser.parse_args()

box = dict(engine="ed", lx=200 if args.quick else 800, ly=30, q=0.05, seed=2)
steady = shaker.Simulation(**box, n0=0.1, t_end=300, t_equil=100)
steady.run()
T_steady = steady.summary()["mean temperature"]

state = steady.state()
T_state = 0.5 * (state["vx"].var() + state["vy"].var())  # the gas's own, at the end of its run
for v in ("vx", "vy"):
    state[v] = state[v] * np.sqrt(args.heat)
pulse = shaker.Simulation(**box, initial_state=state, t_end=200 if args.quick else 600, t_equil=100,
                          sample_every=0.5, observers=["temperature"])
pulse.run()
series = pulse.observe("temperature")
t, T = series["time"], series["temperature"]

# The time at which the excess over the steady temperature has fallen by e.
excess = (T - T_steady) / (T[0] - T_steady)
relaxation = t[np.argmax(excess < np.exp(-1))]
late = T[t >= t[-1] / 2].mean()
print(f"steady temperature: {T_steady:.4f}")
print(f"at the pulse: {T[0]:.4f} ({T[0] / T_state:.4f} x the state's own {T_state:.4f})")
print(f"relaxation time: {relaxation:.2f}")
print(f"late temperature: {late:.4f} ({late / T_steady:.3f} x the steady)")

fig, ax = plt.subplots(figsize=(6, 3.5))
ax.plot(t, T, label="after the pulse")
ax.axhline(T_steady, color="k", ls="--", lw=0.8, label="steady")
ax.axvline(relaxation, color="grey", ls=":", lw=0.8, label="relaxation time")
ax.set_xlabel("t")
ax.set_ylabel("T")
ax.legend()
fig.tight_layout()
fig.savefig(args.out, dpi=120)
print(f"picture: {args.out}")

#!/usr/bin/python3
"""Plots the phase separation of one shaker run: the space-time diagram of rho(x, t) in
gray levels as the paper draws it (darker = denser, time upward) with the edges of the
regions the phase observer confirmed (bubbles red, dense regions blue), the number of
regions of each kind over time, and the phases' densities with the threshold between
them.

Usage: /usr/bin/python3 tools/plot_phases.py RUN.h5 [OUT.png]   (default: RUN.png)
"""

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import input_and_output, text  # noqa: E402


def region_edges(f, lx):
    """Each confirmed region's (dilute, times, left, right), edges folded into [0, lx)."""
    if "/phases/regions/id" not in f:
        return []
    g = f["/phases/regions"]
    ids, dilute = g["id"][:], g["dilute"][:]
    owner, t, left, right = g["history_region"][:], g["history_time"][:], g["history_left"][:], g["history_right"][:]
    out = []
    for k, i in enumerate(ids):
        sel = owner == i
        out.append((bool(dilute[k]), t[sel], np.mod(left[sel], lx), np.mod(right[sel], lx)))
    return out


def draw_edges(ax, times, x, lx, color):
    """One edge over time, broken where it crosses the periodic seam."""
    jumps = np.where(np.abs(np.diff(x)) > lx / 2)[0] + 1
    for tt, xx in zip(np.split(times, jumps), np.split(x, jumps)):
        ax.plot(xx, tt, color=color, lw=0.7)


def main():
    path, out = input_and_output(__doc__)
    with h5py.File(path, "r") as f:
        p = f["/parameters"].attrs
        lx = float(p["lx"])
        title = (f"N = {p['n']}, {lx:g} x {p['ly']:g}, n0 = {p['n0']:.3g}, q = {p['q']:g}, "
                 f"engine {text(f.attrs['engine'])}")
        rho, t_rho = f["/rho_xt/rho"][:], f["/rho_xt/time"][:]
        fig = plt.figure(figsize=(12, 7))
        grid = fig.add_gridspec(2, 2, width_ratios=[2.2, 1])
        st = fig.add_subplot(grid[:, 0])
        st.imshow(rho, aspect="auto", origin="lower", cmap="gray_r", extent=[0, lx, t_rho[0], t_rho[-1]],
                  vmin=0, vmax=np.percentile(rho, 99.5), interpolation="nearest")
        for dilute, t, left, right in region_edges(f, lx):
            color = "tab:red" if dilute else "tab:blue"
            draw_edges(st, t, left, lx, color)
            draw_edges(st, t, right, lx, color)
        st.set(xlabel="x", ylabel="t", xlim=(0, lx), ylim=(t_rho[0], t_rho[-1]),
               title="rho(x, t) (darker = denser); confirmed bubbles red, dense regions blue")
        if "/phases/time" in f:
            ph = f["/phases"]
            t = ph["time"][:]
            counts = fig.add_subplot(grid[0, 1])
            counts.step(t, ph["bubbles"][:], where="post", color="tab:red", label="bubbles")
            counts.step(t, ph["dense_regions"][:], where="post", color="tab:blue", label="dense regions")
            counts.set(xlabel="t", ylabel="regions", title="confirmed regions")
            counts.legend()
            dens = fig.add_subplot(grid[1, 1])
            dens.plot(t, ph["dense_density"][:], color="tab:blue", label="dense phase")
            dens.plot(t, ph["bubble_density"][:], color="tab:red", label="bubble")
            dens.plot(t, ph["threshold"][:], color="gray", ls="--", lw=0.8, label="threshold")
            dens.axhline(float(p["n0"]), color="black", lw=0.6, ls=":", label="n0")
            dens.set(xlabel="t", ylabel="density", title="phase densities (interiors)")
            dens.legend(fontsize=8)
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(out, dpi=110)
    print(f"plot_phases: wrote {out}")


if __name__ == "__main__":
    main()

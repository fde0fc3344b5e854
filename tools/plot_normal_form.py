#!/usr/bin/python3
"""Plots one shaker-normal-form run: the space-time diagram of u(x, t) in gray levels,
darker = denser (larger u), time upward, as the paper's Figs. 3 and 4 (bottom); H(t);
and the number of bubbles against t. Given a shaker-normal-form-diagram file, draws the
phase diagram (the paper's Fig. 5b): each cell's class in the (mean u, eps) plane with
the spinodal eps = -3 u^2 and the coexistence eps = -u^2, the cells that differ from the
lines ringed.

Usage: /usr/bin/python3 tools/plot_normal_form.py RUN.h5 [OUT.png]   (default: RUN.png)
"""

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import input_and_output, text  # noqa: E402


STYLE = {0: dict(marker="o", mfc="white", mec="k", label="stable (noise and nucleus decay)"),
         1: dict(marker="s", mfc="0.6", mec="k", label="metastable (only the nucleus separates)"),
         2: dict(marker="s", mfc="k", mec="k", label="unstable (noise separates)")}


def plot_diagram(f, out):
    c = f["/cells"]
    eps, mean, cls, predicted = c["eps"][:], c["mean"][:], c["stability"][:], c["predicted"][:]
    fig, ax = plt.subplots(figsize=(11, 6))
    for k, style in STYLE.items():
        sel = cls == k
        ax.plot(mean[sel], eps[sel], ls="none", ms=7, **style)
    off = cls != predicted
    ax.plot(mean[off], eps[off], ls="none", marker="o", ms=13, mfc="none", mec="r",
            label=f"differs from the lines ({off.sum()} of {len(cls)})")
    u = np.linspace(0, max(mean.max(), 1e-300) * 1.05, 300)
    ax.plot(u, -3 * u**2, "k--", lw=1, label="spinodal eps = -3 u^2")
    ax.plot(u, -u**2, "k-", lw=1, label="coexistence eps = -u^2")
    ax.axhline(0, color="0.7", lw=0.6)
    ax.set(xlabel="mean u", ylabel="eps", ylim=(eps.min() * 1.1, max(eps.max(), 0) * 1.1 + 1e-5),
           title="normal form: phase diagram (like Fig. 5b)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1))
    config = f["/"].attrs["config"]
    fig.suptitle(text(config)[:120], fontsize=6)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"plot_normal_form: wrote {out}")


def main():
    path, out = input_and_output(__doc__)
    with h5py.File(path, "r") as f:
        if "cells" in f:
            return plot_diagram(f, out)
        p = dict(f["/parameters"].attrs)
        u, t, x = f["/u_xt/u"][:], f["/u_xt/time"][:], f["/u_xt/x"][:]
        ts = f["/timeseries"]
        th, h, bubbles = ts["time"][:], ts["h"][:], ts["bubbles"][:]
    preset = text(p["preset"])
    title = (f"eps = {p['eps']:g}, nu = {p['nu']:g}, L = {p['length']:g}, mean u = {p['mean']:g}"
             + (f" ({preset})" if preset else ""))
    # Gray levels symmetric about the Maxwell point u = 0, saturating at the coexisting
    # phases +- sqrt(-eps): "gray_r" puts the dense phase (u > 0) dark.
    scale = np.sqrt(abs(p["eps"])) if p["eps"] != 0 else max(np.abs(u).max(), 1e-300)
    fig = plt.figure(figsize=(11, 8))
    grid = fig.add_gridspec(2, 2, height_ratios=[3, 1])
    ax = fig.add_subplot(grid[0, :])
    dx = x[1] - x[0] if len(x) > 1 else p["length"]
    im = ax.imshow(u, aspect="auto", origin="lower", cmap="gray_r", vmin=-scale, vmax=scale,
                   extent=[x[0] - dx / 2, x[-1] + dx / 2, t[0], t[-1]], interpolation="nearest")
    fig.colorbar(im, ax=ax, label="u(x, t)  (dark: dense)")
    ax.set(xlabel="x", ylabel="t", title="u(x, t)")
    ax_h = fig.add_subplot(grid[1, 0])
    ax_h.plot(th, h, lw=0.9)
    ax_h.set(xlabel="t", ylabel="H", title="Lyapunov functional H(t)")
    ax_b = fig.add_subplot(grid[1, 1])
    ax_b.step(th, bubbles, where="post", lw=0.9)
    ax_b.set(xlabel="t", ylabel="bubbles", title="number of bubbles")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(f"plot_normal_form: wrote {out}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Plots the phase separation of one shaker run: the space-time diagram of rho(x, t) in
gray levels as the paper draws it (darker = denser, time upward) with the edges of the
regions the phase observer confirmed (bubbles red, dense regions blue) and the bubbles'
densification fronts (orange), the number of
regions of each kind over time, and the phases' densities with the threshold between
them; with particle snapshots, the last one as the paper's Fig. 2 draws it (the height
stretched so that the long box fits). Given an ensemble's file (--ensemble), the members'
nucleation times (their cumulative distribution: the share of seeds that have nucleated by
t) and the bubbles each ended with. Given a file of shaker-phases (the phases found again
in a finished run), its phases over the analysed run's rho(x, t).

Usage: /usr/bin/python3 tools/plot_phases.py RUN.h5 [OUT.png]   (default: RUN.png)
"""

import os

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import input_and_output, text  # noqa: E402


def region_edges(f, lx, gas_frame=False):
    """Each confirmed region's (dilute, times, left, right, fronts), edges folded into
    [0, lx); fronts is a list of (times, x) for the sides where the observer found a
    front (none in files written before fronts were followed)."""
    if "/phases/regions/id" not in f:
        return []
    g = f["/phases/regions"]
    ids, dilute = g["id"][:], g["dilute"][:]
    owner, t, left, right = g["history_region"][:], g["history_time"][:], g["history_left"][:], g["history_right"][:]
    # Positions in the gas's frame (which a table tilted along x carries along), moved
    # back into the table's unless the picture is drawn in the gas's frame too.
    carried = g["history_carried"][:] if "history_carried" in g and not gas_frame else np.zeros_like(t)
    # A side's fronts are drawn where the observer took them for one (a finite speed):
    # the odd step of a noisy row is left out.
    sides = [(g[name][:], g[speed][:]) for name, speed in
             (("history_front_left", "front_speed_left"), ("history_front_right", "front_speed_right"))
             if name in g and speed in g]
    out = []
    for k, i in enumerate(ids):
        sel = owner == i
        fronts = []
        for side, speed in sides:
            if not np.isfinite(speed[k]):
                continue
            seen = sel & np.isfinite(side)
            fronts.append((t[seen], np.mod(side[seen] + carried[seen], lx)))
        out.append((bool(dilute[k]), t[sel], np.mod(left[sel] + carried[sel], lx),
                    np.mod(right[sel] + carried[sel], lx), fronts))
    return out


def draw_edges(ax, times, x, color):
    """One edge over time, as points: a region's edge jumps where it merges or splits."""
    ax.plot(x, times, ".", color=color, ms=2.5, mew=0)


def plot_ensemble(f, out):
    m = f["/members"]
    seeds, times, bubbles = m["seed"][:], m["nucleation_time"][:], m["bubbles"][:]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    done = np.sort(times[np.isfinite(times)])
    if len(done):
        share = np.arange(1, len(done) + 1) / len(seeds)
        ax[0].step(np.concatenate([[0], done]), np.concatenate([[0], share]), where="post")
    ax[0].set(xlabel="t", ylabel="share of seeds nucleated", ylim=(0, 1.05),
              title=f"nucleation times, {len(done)} of {len(seeds)} seeds")
    ax[1].bar([str(int(s)) for s in seeds], bubbles)
    ax[1].set(xlabel="seed", ylabel="bubbles at the end", title="bubbles per seed")
    fig.suptitle(f"ensemble of {len(seeds)} seeds ({text(f.attrs['engine'])})")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def draw_snapshot(ax, f, lx, ly):
    names = sorted(f["/snapshots"].keys())
    s = f["/snapshots"][names[-1]]
    ax.scatter(s["x"][:] % lx, s["y"][:], s=0.3, c="black", linewidths=0)
    ax.set(xlim=(0, lx), ylim=(0, ly), xlabel="x", ylabel="y",
           title=f"disks at t = {float(s.attrs['time']):g} (height stretched)")


def source_of(f, path):
    """The run whose rho(x, t) the phases of f were found in: f itself, or for a file of
    shaker-phases the run it analysed (its `source`, taken beside f when a relative path
    no longer leads there)."""
    if text(f.attrs.get("program", "")) != "shaker-phases":
        return f
    source = text(f.attrs["source"])
    if not os.path.isabs(source) and not os.path.exists(source):
        source = os.path.join(os.path.dirname(path), source)
    return h5py.File(source, "r")


def main():
    path, out = input_and_output(__doc__)
    with h5py.File(path, "r") as f:
        if "/members" in f:
            plot_ensemble(f, out)
            print(f"plot_phases: wrote {out}")
            return
        run = source_of(f, path)
        plot_run(f, run, out)
    print(f"plot_phases: wrote {out}")


def plot_run(f, run, out):
    """The phases held by f over the rho(x, t) and snapshots of run (the same file but for
    shaker-phases' files)."""
    p = run["/parameters"].attrs
    lx = float(p["lx"])
    title = (f"N = {p['n']}, {lx:g} x {p['ly']:g}, n0 = {p['n0']:.3g}, q = {p['q']:g}, "
             f"engine {text(run.attrs['engine'])}")
    rho, t_rho = run["/rho_xt/rho"][:], run["/rho_xt/time"][:]
    # Where the gas's mean flow carried it (a table tilted along x: the whole gas falls).
    # Past a bin, the rows are drawn in the gas's frame, where its phases stand.
    gas_frame = False
    if "/phases/carried" in f and len(f["/phases/carried"]) == len(t_rho):
        carried = f["/phases/carried"][:]
        bin_width = lx / rho.shape[1]
        if np.max(np.abs(carried)) > bin_width:
            gas_frame = True
            shifts = np.rint(carried / bin_width).astype(int)
            rho = np.array([np.roll(row, -s) for row, s in zip(rho, shifts)])
    snapshots = "/snapshots" in run and len(run["/snapshots"]) > 0
    fig = plt.figure(figsize=(12, 8.5 if snapshots else 7))
    grid = fig.add_gridspec(3 if snapshots else 2, 2, width_ratios=[2.2, 1],
                            height_ratios=[1, 1, 0.35] if snapshots else [1, 1])
    st = fig.add_subplot(grid[:2, 0])
    if snapshots:
        draw_snapshot(fig.add_subplot(grid[2, :]), run, lx, float(p["ly"]))
    st.imshow(rho, aspect="auto", origin="lower", cmap="gray_r", extent=[0, lx, t_rho[0], t_rho[-1]],
              vmin=0, vmax=np.nanpercentile(rho, 99.5), interpolation="nearest")  # a lost row: NaN, blank
    for dilute, t, left, right, fronts in region_edges(f, lx, gas_frame):
        color = "red" if dilute else "deepskyblue"
        draw_edges(st, t, left, color)
        draw_edges(st, t, right, color)
        for front_t, front_x in fronts:
            draw_edges(st, front_t, front_x, "orange")
    st.set(xlabel="x in the gas's frame (falling with its mean flow)" if gas_frame else "x", ylabel="t",
           xlim=(0, lx), ylim=(t_rho[0], t_rho[-1]),
           title="rho(x, t) (darker = denser); bubbles red, dense regions blue, fronts orange")
    if "/phases/time" in f:
        ph = f["/phases"]
        t = ph["time"][:]
        counts = fig.add_subplot(grid[0, 1])
        counts.step(t, ph["dense_regions"][:], where="post", color="tab:blue", lw=2.5, label="dense regions")
        counts.step(t, ph["bubbles"][:], where="post", color="tab:red", label="bubbles")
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


if __name__ == "__main__":
    main()

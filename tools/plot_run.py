#!/usr/bin/python3
"""Plots one shaker run: rho(x, t), the profiles n(y), Tx(y), Ty(y), and T(t).

Usage: /usr/bin/python3 tools/plot_run.py RUN.h5 [OUT.png]   (default: RUN.png)
"""

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import input_and_output  # noqa: E402


def main():
    path, out = input_and_output(__doc__)
    with h5py.File(path, "r") as f:
        p = f["/parameters"].attrs
        title = f"N = {p['n']}, {p['lx']:g} x {p['ly']:g}, n0 = {p['n0']:.3g}, q = {p['q']:g}, t_c = {p['tc']:g}"
        fig, ax = plt.subplots(2, 2, figsize=(11, 7))
        rho, t_rho, x = f["/rho_xt/rho"][:], f["/rho_xt/time"][:], f["/rho_xt/x"][:]
        im = ax[0, 0].imshow(rho, aspect="auto", origin="lower", cmap="viridis",
                             extent=[0, p["lx"], t_rho[0], t_rho[-1]])
        fig.colorbar(im, ax=ax[0, 0], label="rho(x, t)")
        ax[0, 0].set(xlabel="x", ylabel="t", title="vertically averaged density")
        ts = f["/timeseries"]
        ax[0, 1].plot(ts["time"][:], ts["temperature"][:], lw=0.8)
        ax[0, 1].axvline(p["t_equil"], color="gray", ls="--", lw=0.8)
        ax[0, 1].set(xlabel="t", ylabel="T", title="mean temperature", yscale="log")
        pr = f["/profiles"]
        ax[1, 0].plot(pr["y"][:], pr["density"][:])
        ax[1, 0].set(xlabel="y", ylabel="n(y)", title="density profile")
        ax[1, 1].plot(pr["y"][:], pr["temperature_x"][:], label="Tx")
        ax[1, 1].plot(pr["y"][:], pr["temperature_y"][:], label="Ty")
        ax[1, 1].set(xlabel="y", ylabel="T(y)", title="temperature profiles", yscale="log")
        ax[1, 1].legend()
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(out, dpi=110)
    print(f"plot_run: wrote {out}")


if __name__ == "__main__":
    main()

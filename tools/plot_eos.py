#!/usr/bin/python3
"""Plots one shaker-eos sweep: p_xx(n0) with error bars and the fitted curve for each q
(like the paper's Fig. 5a), and the (n0, q) phase diagram with the spinodal and
coexistence densities and the critical point (both halves of the paper's Fig. 5a).

Usage: /usr/bin/python3 tools/plot_eos.py SWEEP.h5 [OUT.png]   (default: SWEEP.png)
"""

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from plot_common import input_and_output, text  # noqa: E402


def seed_means(f):
    """{q: (n0, mean p_xx, standard error)} over the seeds of each point."""
    q, n0, pxx = f["points/q"][:], f["points/n0"][:], f["points/pxx"][:]
    curves = {}
    for qq in np.unique(q):
        rows = q == qq
        ns = np.unique(n0[rows])
        mean = np.array([pxx[rows & (n0 == n)].mean() for n in ns])
        err = np.array([pxx[rows & (n0 == n)].std(ddof=1) / np.sqrt((rows & (n0 == n)).sum()) for n in ns])
        curves[qq] = (ns, mean, err)
    return curves


def fitted(group, n):
    a = group.attrs
    s = (n - a["fit_centre"]) / a["fit_scale"]
    return np.polynomial.polynomial.polyval(s, group["fit_coefficients"][:])


def main():
    path, out = input_and_output(__doc__)
    with h5py.File(path, "r") as f:
        curves = seed_means(f)
        groups = [f["analysis"][k] for k in sorted(f["analysis"], key=lambda k: f["analysis"][k].attrs["q"])]
        summary = {k: text(v) if isinstance(v, (bytes, str)) else v for k, v in f["summary"].attrs.items()}
        fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5))
        colours = plt.cm.viridis(np.linspace(0, 0.9, len(groups)))
        diagram = []
        for g, colour in zip(groups, colours):
            q = g.attrs["q"]
            ns, mean, err = curves[q]
            # Scaled by the curve's own mean so that every q fits on one plot.
            scale = mean.mean()
            label = f"q = {q:g}" + (" (loop)" if g.attrs.get("loop", 0) else "")
            left.errorbar(ns, mean / scale, yerr=err / scale, fmt="o", ms=3, color=colour, label=label)
            if "fit_coefficients" in g:
                fine = np.linspace(ns.min(), ns.max(), 300)
                left.plot(fine, fitted(g, fine) / scale, color=colour, lw=1)
            if g.attrs.get("loop", 0):
                row = [q, g.attrs["spinodal_low"], g.attrs["spinodal_high"], g.attrs["spinodal_low_error"],
                       g.attrs["spinodal_high_error"], np.nan, np.nan, np.nan, np.nan]
                if "coexistence_low" in g.attrs:
                    row[5:] = [g.attrs["coexistence_low"], g.attrs["coexistence_high"],
                               g.attrs["coexistence_low_error"], g.attrs["coexistence_high_error"]]
                diagram.append(row)
        left.set_xlabel("n0 = N / (Lx Ly)")
        left.set_ylabel("p_xx / its mean over the sweep's n0")
        left.set_title("equation of state (mean and standard error over seeds; fit)")
        left.legend(fontsize=8)

        if diagram:
            d = np.array(diagram)
            right.errorbar(d[:, 1], d[:, 0], xerr=d[:, 3], fmt="s", color="C0", label="spinodal")
            right.errorbar(d[:, 2], d[:, 0], xerr=d[:, 4], fmt="s", color="C0")
            right.errorbar(d[:, 5], d[:, 0], xerr=d[:, 7], fmt="o", color="C3", label="coexistence")
            right.errorbar(d[:, 6], d[:, 0], xerr=d[:, 8], fmt="o", color="C3")
        for g in groups:
            if not g.attrs.get("loop", 0):
                right.axhline(g.attrs["q"], color="0.8", lw=0.8, zorder=0)
        if "critical q" in summary:
            qc, qe = (float(v) for v in str(summary["critical q"]).split("+-"))
            nc, ne = (float(v) for v in str(summary["critical n0"]).split("+-"))
            right.errorbar([nc], [qc], xerr=[ne], yerr=[qe], fmt="*", ms=12, color="k", label="critical point")
        right.set_xlabel("n0")
        right.set_ylabel("q")
        right.set_title("phase diagram (gray lines: q without a loop)")
        right.legend(fontsize=8)
        sweep = f["/"].attrs.get("config", f["/"].attrs.get("sweep", ""))  # "sweep": older files
        fig.suptitle(text(sweep)[:110], fontsize=7)
        fig.tight_layout()
        fig.savefig(out, dpi=110)
    print(f"plot_eos: wrote {out}")


if __name__ == "__main__":
    main()

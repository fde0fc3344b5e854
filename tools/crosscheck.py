#!/usr/bin/python3
"""Cross-validation of the soft-disk DEM against the event-driven hard-disk reference.

Runs shaker-box with --engine ed and --engine dem at several contact times t_c, with
independent seeds, in the paper's tall narrow box (docs/physics.md: Lx << Ly, too narrow for the
instability), and compares p_xx, the mean temperature, the collision rate per particle and
the profiles n(y), Tx(y), Ty(y). Error bars are standard errors over seeds (each seed's
window is several thousand time units, longer than the temperature's slow wander). Prints
a table per q, writes all of it to an HDF5 file, and exits non-zero if at the smallest t_c
the DEM differs from ED by more than 3 combined standard errors (plus `--allowance`), or a
profile's mean squared deviation in units of its error exceeds twice what equal profiles
give.

Usage: /usr/bin/python3 tools/crosscheck.py BUILD_BIN_DIR OUT.h5 [--quick] [--contact-law LAW]
"""
import argparse
import concurrent.futures
import os
import sys
import tempfile

import h5py
import numpy as np

from shaker_runs import PROFILES, SCALARS, mean_and_error, profile_mean_z2, run_box


def tall_box_flags(engine, q, tc, seed, lx, t_end, t_equil, contact_law):
    """shaker-box flags of one run in the tall narrow box (Ly = 100, n0 = 0.15), serial."""
    flags = {"engine": engine, "lx": lx, "ly": 100, "n0": 0.15, "q": q, "tc": tc, "t-end": t_end,
             "t-equil": t_equil, "seed": seed, "threads": 1, "quiet": True, "rho-every": t_end, "profile-bin": 2}
    if engine == "dem":
        flags["contact-law"] = contact_law
    return flags


def run(box, out, engine, q, tc, seed, args):
    return run_box(box, out, tall_box_flags(engine, q, tc, seed, args.lx, args.t_end, args.t_equil, args.contact_law))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("bin")
    p.add_argument("out")
    p.add_argument("--quick", action="store_true", help="fewer seeds and shorter runs (a smoke test)")
    p.add_argument("--allowance", type=float, default=0.005, help="relative allowance added to 3 sigma")
    p.add_argument("--contact-law", default="linear", help="the DEM's contact law (shaker-box --contact-law)")
    args = p.parse_args()
    args.lx = 20
    args.t_end, args.t_equil = (2500, 500) if args.quick else (6000, 1000)
    # Seeds where they are cheap: ED costs ~1/10 to 1/80 of the DEM, and the DEM at long t_c
    # ~1/10 of the DEM at short t_c, so long-t_c differences get the smallest error bars.
    seeds_ed = 4 if args.quick else 24
    # Long contact times make the soft-disk error stand out of the statistical error, so
    # that its order can be measured; short ones show the convergence.
    tcs = [0.02, 0.01] if args.quick else [0.08, 0.04, 0.02, 0.01, 0.005]
    # The smallest t_c, the one the test asserts, gets as many seeds as ED: from 6 seeds the
    # error bar is itself uncertain (Student's t with 5 degrees of freedom), and a block of
    # 6 seeds sat 2.4 of its error bars low where all 24 agreed within 0.4.
    seeds_dem = {tc: 4 for tc in tcs} if args.quick else {0.08: 16, 0.04: 16, 0.02: 8, 0.01: 6, 0.005: seeds_ed}
    qs = [0.02] if args.quick else [0.02, 0.005]
    box = os.path.join(args.bin, "shaker-box")

    failures = []
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp, h5py.File(args.out + ".partial", "w") as h5, \
            concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
        h5.attrs["lx"], h5.attrs["ly"], h5.attrs["n0"] = args.lx, 100, 0.15
        h5.attrs["t_end"], h5.attrs["t_equil"] = args.t_end, args.t_equil
        h5.attrs["contact_law"] = args.contact_law
        jobs = {}
        for q in qs:
            for seed in range(1, seeds_ed + 1):
                jobs[(q, "ed", 0, seed)] = pool.submit(run, box, f"{tmp}/ed-{q}-{seed}.h5", "ed", q, 0.01, seed, args)
            for tc in tcs:
                for seed in range(1, seeds_dem[tc] + 1):
                    jobs[(q, "dem", tc, seed)] = pool.submit(run, box, f"{tmp}/dem-{q}-{tc}-{seed}.h5", "dem", q, tc,
                                                             seed, args)
        results = {k: v.result() for k, v in jobs.items()}

        for q in qs:
            ed = [results[(q, "ed", 0, s)] for s in range(1, seeds_ed + 1)]
            g = h5.create_group(f"q={q}")
            print(f"\nq = {q}: ED {seeds_ed} seeds, DEM ({args.contact_law}) seeds per t_c {seeds_dem}, "
                  f"window {args.t_end - args.t_equil}")
            print(f"{'quantity':28s} {'t_c':>7s} {'ED':>10s} {'DEM':>10s} {'diff %':>8s} {'err %':>7s} "
                  f"{'cost DEM/ED':>11s}")
            ed_cost = np.mean([r["wall seconds per time unit"] for r in ed])
            for key in SCALARS:
                e_mean, e_err = mean_and_error(ed, key)
                significant = []  # (t_c, |difference|) where it exceeds twice its error
                for tc in tcs:
                    dem = [results[(q, "dem", tc, s)] for s in range(1, seeds_dem[tc] + 1)]
                    d_mean, d_err = mean_and_error(dem, key)
                    diff, err = (d_mean - e_mean) / e_mean, np.hypot(d_err, e_err) / e_mean
                    cost = np.mean([r["wall seconds per time unit"] for r in dem]) / ed_cost
                    if abs(diff) > 2 * err:
                        significant.append((tc, abs(diff)))
                    print(f"{key:28s} {tc:7.3f} {e_mean:10.5g} {d_mean:10.5g} {100 * diff:8.2f} {100 * err:7.2f} "
                          f"{cost:11.1f}")
                    row = g.create_group(f"{key}/tc={tc}")
                    row.attrs.update({"ed": e_mean, "ed_error": e_err, "dem": d_mean, "dem_error": d_err,
                                      "relative_difference": diff, "relative_error": err, "cost_ratio": cost})
                    if tc == tcs[-1] and abs(diff) > 3 * err + args.allowance:
                        failures.append(f"q={q} {key} at t_c={tc}: {100 * diff:.2f}% +- {100 * err:.2f}%")
                # Order of convergence: slope of log |difference| against log t_c over the
                # contact times where the difference stands out of the statistical error.
                if len(significant) >= 2:
                    t, d = np.log([a for a, _ in significant]), np.log([b for _, b in significant])
                    order = float(np.polyfit(t, d, 1)[0])
                    g[key].attrs["order_estimate"] = order
                    print(f"{'':28s} order of convergence {order:.2f} (from t_c = "
                          f"{', '.join(str(a) for a, _ in significant)})")
                else:
                    print(f"{'':28s} order of convergence: the difference stands out at fewer than 2 t_c")
            for name in PROFILES:
                e_mean, e_err = mean_and_error(ed, name)
                for tc in tcs:
                    dem = [results[(q, "dem", tc, s)] for s in range(1, seeds_dem[tc] + 1)]
                    d_mean, d_err = mean_and_error(dem, name)
                    chi2, expected, bins = profile_mean_z2(dem, ed, name)
                    print(f"profile {name:20s} {tc:7.3f}   mean (diff / err)^2 over {bins} bins: {chi2:6.2f}"
                          f" (expected {expected:.2f} if equal)")
                    pg = g.create_group(f"profiles/{name}/tc={tc}")
                    pg["y"], pg["ed"], pg["ed_error"] = ed[0]["y"], e_mean, e_err
                    pg["dem"], pg["dem_error"] = d_mean, d_err
                    pg.attrs["mean_squared_z"] = chi2
                    pg.attrs["mean_squared_z_expected"] = expected
                    if tc == tcs[-1] and chi2 > 2 * expected:
                        failures.append(f"q={q} profile {name} at t_c={tc}: mean z^2 = {chi2:.2f}, "
                                        f"expected {expected:.2f}")
        h5.attrs["failures"] = "; ".join(failures)
    os.replace(args.out + ".partial", args.out)
    print(f"\nwrote {args.out}")
    for f in failures:
        print("FAIL:", f)
    print(f"{int(not failures)} passed, {int(bool(failures))} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

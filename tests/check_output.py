"""Checks a shaker-box output file: layout, consistency with the printed summary, physics."""
import sys

import h5py
import numpy as np

path, stdout_path = sys.argv[1], sys.argv[2]
failures = []


def check(condition, what):
    print(("ok: " if condition else "FAIL: ") + what)
    if not condition:
        failures.append(what)


with h5py.File(path, "r") as f:
    for attr in ["program", "version", "git_commit", "config", "engine"]:
        check(attr in f.attrs, f"root attribute {attr}")
    engine = f.attrs["engine"]
    engine = engine.decode() if isinstance(engine, bytes) else engine
    print(f"engine: {engine}")
    p = f["/parameters"].attrs
    n, lx, ly = int(p["n"]), p["lx"], p["ly"]
    ts = f["/timeseries"]
    t = ts["time"][:]
    check(len(t) == 41 and abs(t[-1] - 20) < 1e-9, f"41 samples to t = 20 (got {len(t)})")
    for name in ["temperature", "temperature_x", "temperature_y", "momentum_x", "pxx_kinetic", "collisions",
                 "bottom_wall_hits", "injected_energy", "dissipated_energy"]:
        check(name in ts and ts[name].shape == t.shape, f"/timeseries/{name} has one value per sample")
    px = ts["momentum_x"][:]
    check(np.max(np.abs(px - px[0])) < 1e-10, "P_x conserved in the time series")
    check(np.all(np.diff(ts["collisions"][:]) >= 0), "collision count is cumulative")
    rho = f["/rho_xt/rho"][:]
    check(rho.shape == (11, 8), f"rho(x, t) is 11 rows x 8 bins (got {rho.shape})")
    check(np.allclose(rho.mean(axis=1), n / (lx * ly), rtol=1e-12), "every rho(x, t) row holds all the mass")
    check(f["/rho_xt/rho"].compression == "gzip" and f["/rho_xt/rho"].maxshape[0] is None,
          "rho(x, t) is compressed and extendable")
    prof = f["/profiles"]
    dy = np.diff(prof["y"][:])[0]
    check(abs(prof["density"][:].sum() * dy * lx - n) < 1e-9 * n, "n(y) integrates to N")
    check(len(f["/snapshots"]) == 3, "snapshots at t = 0, 10, 20")
    snap = f["/snapshots/000001"]
    check(sorted(snap["id"][:]) == list(range(n)), "snapshot holds every id once")
    summary = dict(f["/summary"].attrs)
    printed = {}
    for line in open(stdout_path):
        if ": " in line:
            k, v = line.rstrip("\n").split(": ", 1)
            printed[k] = v
    own = (["steps", "particle-steps/s"] if engine == "dem"
           else ["events", "events/s", "collisions made elastic", "share made elastic"])
    for key in ["simulated time", "collisions", "collision rate per particle", "mean temperature", "pxx",
                "injected power", "dissipated power", "wall seconds", "collisions/s", "state digest"] + own:
        check(key in summary and key in printed, f"summary has '{key}' in file and on stdout")
    check(abs(float(printed["pxx"]) - summary["pxx"]) <= 1e-9 * abs(summary["pxx"]), "printed p_xx equals stored")
    check(printed["state digest"] == summary["state digest"].decode() if isinstance(summary["state digest"], bytes)
          else printed["state digest"] == summary["state digest"], "printed digest equals stored")
    if engine == "dem":
        # The calibration matches the energy loss: <e^2> over contact phases is alpha^2.
        check(abs(f["/contact"].attrs["restitution_scheme_mean_square"] ** 0.5 - p["restitution"]) < 1e-9,
              "the scheme's root-mean-square restitution equals the requested one")

print(f"{len(failures) == 0 and 1 or 0} passed, {len(failures) and 1 or 0} failed")
sys.exit(1 if failures else 0)

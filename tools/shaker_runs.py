"""Running shaker-box from the tools, and the seed statistics they share.

One run: `run_box` starts shaker-box with the given flags, waits for it with os.wait4 so
that the child's own CPU seconds are known (robust to other load on a shared machine,
unlike wall time), and reads the summary scalars, the wall seconds per time unit the run
reports, the profiles n(y), Tx(y), Ty(y), and whatever an `extract(h5file)` callback
returns. Statistics over independent seeds: `mean_and_error` (standard error of the
mean), `relative_difference` (DEM against ED, with the combined error) and
`profile_mean_z2` (mean squared deviation of two profiles in units of their error, with
the value equal profiles give).

Used by tools/crosscheck.py and tools/accuracy_cost.py.
"""
import os
import subprocess

import h5py
import numpy as np

SCALARS = ["pxx", "mean temperature", "collision rate per particle"]
PROFILES = ["density", "temperature_x", "temperature_y"]


def box_command(box, out, flags):
    """shaker-box command line: `flags` maps flag names without dashes to values (True: a bare flag)."""
    cmd = [box]
    for name, value in flags.items():
        cmd.append("--" + name)
        if value is not True:
            cmd.append(str(value))
    return cmd + ["--out", out]


def run_box(box, out, flags, extract=None):
    """Runs shaker-box (stdout discarded, stderr passed through) and returns its results.

    Keys: the SCALARS, "wall seconds per time unit", "cpu seconds" (user + system of the
    child), "n", "t_end", the PROFILES and "y", and what `extract(f)` returns for the
    open output file. Raises subprocess.CalledProcessError if the run fails.
    """
    cmd = box_command(box, out, flags)
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        raise subprocess.CalledProcessError(proc.returncode, cmd)
    values = {"cpu seconds": usage.ru_utime + usage.ru_stime}
    with h5py.File(out, "r") as f:
        s = f["/summary"].attrs
        values.update({k: float(s[k]) for k in SCALARS})
        values["wall seconds per time unit"] = float(s["wall seconds per time unit"])
        values["n"] = int(f["/parameters"].attrs["n"])
        values["t_end"] = float(f["/parameters"].attrs["t_end"])
        for name in PROFILES:
            values[name] = f["/profiles/" + name][:]
        values["y"] = f["/profiles/y"][:]
        if extract is not None:
            values.update(extract(f))
    return values


def mean_and_error(samples, key):
    """Mean over seeds and its standard error (elementwise for profiles)."""
    a = np.array([s[key] for s in samples], dtype=float)
    return a.mean(axis=0), a.std(axis=0, ddof=1) / np.sqrt(len(a))


def relative_difference(dem, ed, key):
    """(DEM - ED) / ED of the seed means, and its error from both standard errors."""
    e_mean, e_err = mean_and_error(ed, key)
    d_mean, d_err = mean_and_error(dem, key)
    return (d_mean - e_mean) / e_mean, np.hypot(d_err, e_err) / abs(e_mean)


def profile_mean_z2(dem, ed, name):
    """Mean over bins of z^2, z = (DEM - ED) / combined error, and what equal profiles give.

    With errors estimated from k DEM seeds (the DEM's error dominates), z is Student-t
    distributed with ~k - 1 degrees of freedom: E[z^2] = nu / (nu - 2). Returns
    (mean z^2, expected, number of bins used).
    """
    e_mean, e_err = mean_and_error(ed, name)
    d_mean, d_err = mean_and_error(dem, name)
    err = np.hypot(e_err, d_err)
    ok = np.isfinite(e_mean) & np.isfinite(d_mean) & (err > 0)
    z = (d_mean - e_mean)[ok] / err[ok]
    nu = len(dem) - 1
    expected = nu / (nu - 2) if nu > 2 else float("inf")
    return float(np.mean(z ** 2)), expected, int(ok.sum())

#!/usr/bin/python3
"""Accuracy against cost of the soft-disk DEM, with the event-driven hard-disk engine (ED) as reference.

Tall narrow box of the cross-validation (Lx 20, Ly 100, n0 0.15, q 0.02, N = 300): a
sweep of the contact time t_c at 20 steps per contact and a sweep of the steps per contact
at t_c = 0.01. For each setting, over independent seeds (each seed's window is thousands
of time units, longer than the slow temperature wander of docs/physics.md), the relative
difference DEM - ED of p_xx, the mean temperature and the collision rate per particle,
with the error combined from both engines' standard errors; the profiles n(y), Tx(y),
Ty(y) as mean z^2 over bins. Cost: CPU seconds of each child (os.wait4) per particle per
unit of simulated time, both engines serial, from a calibration pass after the accuracy
runs: two rounds of one run per setting, the settings interleaved so that all meet the
same load (CPU time resists time-slicing by other work, not its competition for caches
and memory, which here added up to 20-30%), the least of the rounds taken. The mean over
the accuracy runs and the wall seconds per time unit of their summaries are kept beside it.

Where the DEM reaches 1%: the differences are fitted against t_c (generalized least
squares, with the ED reference's error common to every point): diff = a t_c through the
origin (the first order in the softness, Barker-Henderson) over t_c <= 0.16, and
diff = a t_c + b t_c^2 over every t_c. Each fit's chi^2 is reported; the crossing of
|diff| = 1% and its uncertainty come from the fit whose chi^2 is acceptable (parameters
sampled from the fit's covariance, inflated by chi^2 / dof when that exceeds 1). A cost
model c0 + c1 / t_c turns the crossing into a cost relative to ED.

A phase-separating scene (Lx 400, Ly 20, n0 0.2, q 0.08: one dense band within ~1000
time units): the dense-phase density (mean of the densest quarter of the rho(x) bins over
the late window, over n0), DEM at three t_c against ED, with seeds and costs.

Writes OUT_DIR/accuracy_cost.json and OUT_DIR/accuracy_cost.png, prints the table, the
fits and the recommendation. Each run's results are cached in OUT_DIR/runs/*.json and
reused when the script is run again (delete OUT_DIR/runs to measure afresh).

Usage: /usr/bin/python3 tools/accuracy_cost.py BIN_DIR OUT_DIR [--quick] [--jobs 2]
"""
import argparse
import concurrent.futures
import json
import math
import os
import platform
import subprocess
import sys
import time

import numpy as np

from shaker_runs import PROFILES, SCALARS, mean_and_error, profile_mean_z2, relative_difference, run_box

TALL = {"lx": 20, "ly": 100, "n0": 0.15, "q": 0.02}
SCENE = {"lx": 400, "ly": 20, "n0": 0.2, "q": 0.08}
TARGET = 0.01  # the agreement the issue asks for: 1% on p_xx and the mean temperature
LINEAR_TC_MAX = 0.16  # the through-origin fit uses t_c up to this
SHORT = {"pxx": "p_xx", "mean temperature": "T", "collision rate per particle": "coll"}


# ---------------------------------------------------------------------------- plans
def plans(quick, model="linear"):
    """(tall-box settings, scene settings, cost calibration). A setting: engine, tc, spc,
    seeds, t_end, t_equil, the DEM's contact model; the calibration: t_end of its runs per
    part, and rounds."""
    def s(engine, tc, spc, seeds, t_end, t_equil):
        return {"engine": engine, "tc": tc, "spc": spc, "seeds": seeds, "t_end": t_end, "t_equil": t_equil,
                "model": model if engine == "dem" else None}
    if quick:
        tall = [s("ed", None, None, 8, 3000, 500), s("dem", 0.16, 20, 3, 2500, 500),
                s("dem", 0.04, 20, 3, 2500, 500), s("dem", 0.04, 10, 3, 2500, 500)]
        scene = [s("ed", None, None, 3, 1500, 1000), s("dem", 0.16, 20, 2, 1500, 1000)]
        return tall, scene, {"tall": 1500, "scene": 1200, "rounds": 1}
    if model == "matched":
        # Matched contacts leave the first order in t_c behind, so the sweep reaches to the
        # largest t_c the overlap check allows (0.39 at the thermal wall), and the steps per
        # contact are swept at a long t_c, where they would save the most.
        # Between 0.16 and 0.32 the curve bends (the temperature's difference is +0.5% at
        # 0.16, +2.0% at 0.32): points there place its 1% crossing, which a line fitted
        # below 0.16 cannot.
        tall = [s("ed", None, None, 96, 31000, 1000),
                s("dem", 0.32, 20, 8, 21000, 1000), s("dem", 0.28, 20, 12, 31000, 1000),
                s("dem", 0.24, 20, 12, 31000, 1000), s("dem", 0.20, 20, 12, 31000, 1000),
                s("dem", 0.16, 20, 16, 31000, 1000),
                s("dem", 0.08, 20, 16, 31000, 1000), s("dem", 0.04, 20, 12, 31000, 1000),
                s("dem", 0.02, 20, 8, 31000, 1000),
                s("dem", 0.08, 5, 12, 31000, 1000), s("dem", 0.08, 10, 12, 31000, 1000),
                s("dem", 0.16, 5, 12, 31000, 1000), s("dem", 0.16, 10, 12, 31000, 1000)]
        scene = [s("ed", None, None, 24, 4000, 2000), s("dem", 0.16, 20, 10, 4000, 2000),
                 s("dem", 0.08, 20, 10, 4000, 2000), s("dem", 0.04, 20, 8, 4000, 2000)]
        return tall, scene, {"tall": 6000, "scene": 3000, "rounds": 2}
    # Per-seed windows of 15000-30000 time units; seeds where the points weigh most in
    # the fit (long t_c: the difference is largest there and the DEM cheapest), and ED's
    # many seeds cost little. Relative error of a mean over a total window tau:
    # ~sqrt(12 / tau) for T and p_xx in this box (measured with ED).
    tall = [s("ed", None, None, 96, 31000, 1000),
            s("dem", 0.32, 20, 8, 21000, 1000), s("dem", 0.16, 20, 16, 31000, 1000),
            s("dem", 0.08, 20, 16, 31000, 1000), s("dem", 0.04, 20, 12, 31000, 1000),
            s("dem", 0.02, 20, 8, 31000, 1000), s("dem", 0.01, 20, 8, 21000, 1000),
            s("dem", 0.005, 20, 6, 16000, 1000),
            s("dem", 0.01, 5, 8, 21000, 1000), s("dem", 0.01, 10, 8, 21000, 1000),
            s("dem", 0.01, 40, 6, 16000, 1000)]
    # The band forms by t ~ 1000 and its density levels off by t ~ 2000 (ED, 8 seeds).
    scene = [s("ed", None, None, 24, 4000, 2000), s("dem", 0.16, 20, 10, 4000, 2000),
             s("dem", 0.04, 20, 10, 4000, 2000), s("dem", 0.01, 20, 8, 4000, 2000)]
    # Cost calibration: runs of these lengths (t_end), interleaved over the settings.
    return tall, scene, {"tall": 6000, "scene": 3000, "rounds": 2}


def label(st):
    if st["engine"] == "ed":
        return "ED"
    return f"t_c {st['tc']:g} / {st['spc']:g}{' matched' if st.get('model') == 'matched' else ''}"


def key_of(st):
    if st["engine"] == "ed":
        return "ed"
    return f"dem{'-matched' if st.get('model') == 'matched' else ''}-tc{st['tc']:g}-spc{st['spc']:g}"


def estimated_cpu(scene_flags, st):
    """Rough CPU seconds of one run (for the order of the jobs and the progress estimate)."""
    n = scene_flags["n0"] * scene_flags["lx"] * scene_flags["ly"]
    per = 3e-7 if st["engine"] == "ed" else 1.3e-6 + 3.6e-9 * st["spc"] / st["tc"]
    return n * st["t_end"] * per


# ------------------------------------------------------------------------ runs
def scene_observables(t_equil):
    """extract() for the phase-separating scene: rho(x) over the late window t >= t_equil."""
    def extract(f):
        rho, t = f["/rho_xt/rho"][:], f["/rho_xt/time"][:]
        n0 = float(f["/parameters"].attrs["n0"])
        late = np.sort(rho[t >= t_equil], axis=1)
        k = late.shape[1] // 4
        return {"dense density": float(late[:, -k:].mean() / n0),  # densest quarter of the bins
                "dilute density": float(late[:, :k].mean() / n0),  # most dilute quarter
                "contrast": float(late.std(axis=1).mean() / n0)}   # rms of rho(x) / n0
    return extract


def one_run(box, run_dir, name, flags, extract, keep_h5):
    """Runs (or reloads from the cache) one shaker-box run; returns its values."""
    cache = os.path.join(run_dir, name + ".json")
    if os.path.exists(cache):
        with open(cache) as fh:
            v = json.load(fh)
        v["reused"] = True
        return {k: np.array(x) if isinstance(x, list) else x for k, x in v.items()}
    out = os.path.join(run_dir, name + ".h5")
    if os.path.exists(out):
        os.remove(out)
    v = run_box(box, out, flags, extract)
    if not keep_h5:
        os.remove(out)
    with open(cache + ".partial", "w") as fh:
        json.dump({k: x.tolist() if isinstance(x, np.ndarray) else x for k, x in v.items()}, fh)
    os.replace(cache + ".partial", cache)
    v["reused"] = False
    return v


def run_flags(part, st, seed, t_end, t_equil):
    # --overwrite: a run of an invocation that was stopped left a stopped run under its name,
    # which this tool does not continue (a run's cache entry is written only once it ends).
    flags = {"engine": st["engine"], **(TALL if part == "tall" else SCENE), "t-end": t_end,
             "t-equil": t_equil, "seed": seed, "threads": 1, "quiet": True, "overwrite": True}
    if st["engine"] == "dem":
        flags.update({"tc": st["tc"], "steps-per-contact": st["spc"], "contact-law": st.get("model") or "linear"})
    if part == "tall":
        flags.update({"rho-every": t_end, "profile-bin": 2})
    else:
        flags.update({"rho-every": 10, "rho-bin": 4, "profile-bin": 1})
    return flags


def run_all(box, run_dir, jobs, tall, scene, calibration):
    """Runs every seed of every setting, longest first, then the cost calibration: `rounds`
    rounds of one short run per setting, the settings interleaved so that each meets the
    same load of the machine. `jobs` runs at a time; prints progress."""
    tasks = []  # (result key, name, flags, extract, keep the file, estimated CPU s)
    for part, settings, base in (("tall", tall, 1), ("scene", scene, 100001)):
        for i, st in enumerate(settings):
            extract = scene_observables(st["t_equil"]) if part == "scene" else None
            for k in range(st["seeds"]):
                seed = base + 1000 * i + k
                tasks.append(((part, i), f"{part}-{key_of(st)}-seed{seed}-t{st['t_end']:g}",
                              run_flags(part, st, seed, st["t_end"], st["t_equil"]), extract, part == "scene",
                              estimated_cpu(TALL if part == "tall" else SCENE, st)))
    tasks.sort(key=lambda t: -t[-1])
    for r in range(calibration["rounds"]):
        order = [(part, i, st) for part, settings in (("tall", tall), ("scene", scene)) for i, st in enumerate(settings)]
        for part, i, st in (order if r % 2 == 0 else order[::-1]):
            t_end = calibration[part]
            seed = 900001 + 50000 * (part == "scene") + 1000 * i + r
            tasks.append((("cal-" + part, i), f"cal-{part}-{key_of(st)}-seed{seed}-t{t_end:g}",
                          run_flags(part, st, seed, t_end, t_end / 2), None, False,
                          estimated_cpu(TALL if part == "tall" else SCENE, {**st, "t_end": t_end})))
    total_est = sum(t[-1] for t in tasks)
    print(f"{len(tasks)} runs, ~{total_est / 60:.0f} CPU minutes estimated, {jobs} at a time", flush=True)
    results, done_est, start = {}, 0.0, time.time()
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = {pool.submit(one_run, box, run_dir, t[1], t[2], t[3], t[4]): t for t in tasks}
        for n, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            key, name, *_, est = futures[fut]
            v = fut.result()
            results.setdefault(key, []).append(v)
            done_est += est
            elapsed = time.time() - start
            left = elapsed / done_est * (total_est - done_est) if done_est > 0 else 0
            print(f"[{n:3d}/{len(tasks)}] {name:44s} {v['cpu seconds']:7.1f} CPU s"
                  f"{' (cached)' if v['reused'] else ''}   elapsed {elapsed / 60:5.1f} min, ~{left / 60:4.1f} min left",
                  flush=True)
    return results


# ------------------------------------------------------------------- statistics
def chi2_sf(x, dof):
    """P(chi^2_dof > x), from the series of the regularized lower incomplete gamma function."""
    if dof <= 0:
        return float("nan")
    a, z = dof / 2, x / 2
    if z <= 0:
        return 1.0
    term = total = 1 / a
    n = 0
    while term > 1e-15 * total and n < 100000:
        n += 1
        term *= z / (a + n)
        total += term
    return max(0.0, 1 - math.exp(a * math.log(z) - z - math.lgamma(a)) * total)


def gls(t, d, cov, powers):
    """Generalized least squares of d = sum_p beta_p t^p with the covariance `cov` of d."""
    x = np.stack([t ** p for p in powers], axis=1)
    ci = np.linalg.inv(cov)
    pcov = np.linalg.inv(x.T @ ci @ x)
    beta = pcov @ x.T @ ci @ d
    r = d - x @ beta
    chi2, dof = float(r @ ci @ r), len(d) - len(powers)
    scale = max(1.0, chi2 / dof) if dof > 0 else 1.0
    return {"powers": list(powers), "params": beta.tolist(), "param_errors": np.sqrt(np.diag(pcov * scale)).tolist(),
            "covariance": (pcov * scale).tolist(), "chi2": chi2, "dof": dof,
            "p_value": chi2_sf(chi2, dof) if dof > 0 else None, "errors_inflated_by": math.sqrt(scale),
            "tc_range": [float(t.min()), float(t.max())]}


def predict(fit, t):
    """Model value and its standard error at contact times t."""
    t = np.atleast_1d(np.asarray(t, dtype=float))
    x = np.stack([t ** p for p in fit["powers"]], axis=1)
    cov = np.array(fit["covariance"])
    return x @ np.array(fit["params"]), np.sqrt(np.einsum("ij,jk,ik->i", x, cov, x))


def crossing(fit):
    """Where |diff| reaches TARGET by the fit: the smallest t_c with |model| >= 1% (best
    estimate), with |model| + sigma and |model| - sigma >= 1% (the 68% interval, by
    inverting the fit's band: the upper end is inf when the band still holds 0 at t_c = 1),
    and with |model| + 2 sigma >= 1% (a 95% lower bound: below it the DEM is within 1%)."""
    grid = np.geomspace(1e-3, 1.0, 3000)
    m, e = predict(fit, grid)

    def first(reached):
        return float(grid[np.argmax(reached)]) if reached.any() else float("inf")
    return {"tc": first(np.abs(m) >= TARGET), "tc_low": first(np.abs(m) + e >= TARGET),
            "tc_high": first(np.abs(m) - e >= TARGET), "tc_lower_95": first(np.abs(m) + 2 * e >= TARGET)}


def fit_cost(tcs, costs):
    """cost(t_c) = c0 + c1 / t_c at fixed steps per contact, least squares in relative terms."""
    tcs, costs = np.asarray(tcs), np.asarray(costs)
    a = np.stack([np.ones_like(tcs), 1 / tcs], axis=1) / costs[:, None]
    c, *_ = np.linalg.lstsq(a, np.ones_like(tcs), rcond=None)
    return [float(c[0]), float(c[1])]


def cost_at(model, tc):
    return model[0] + model[1] / tc


# ---------------------------------------------------------------------- analysis
def cpu_per_particle_time(runs):
    return np.array([r["cpu seconds"] / (r["n"] * r["t_end"]) for r in runs])


def cost_of(runs, calibration_runs):
    """CPU seconds per particle per time unit: the least of the calibration rounds (the load
    of a shared machine only adds; the rounds interleave the settings, so every setting
    meets the same load), with the spread over rounds (max / min - 1); the mean over the
    accuracy runs, which ran setting after setting and so under different loads; the mean
    wall seconds per time unit of the accuracy runs' summaries."""
    sweep = cpu_per_particle_time(runs)
    cal = cpu_per_particle_time(calibration_runs) if calibration_runs else sweep
    return {"cpu_s_per_particle_time": float(cal.min()), "calibration_spread": float(cal.max() / cal.min() - 1),
            "calibration_runs": len(calibration_runs), "cpu_s_per_particle_time_sweep": float(sweep.mean()),
            "wall_s_per_time_unit": float(np.mean([r["wall seconds per time unit"] for r in runs]))}


def analyse_part(settings, results, part, extra_keys=()):
    """Per-setting differences against ED (the part's first setting), costs, profile z^2."""
    ed_runs = results[(part, 0)]
    ed_cost = cost_of(ed_runs, results.get(("cal-" + part, 0), []))["cpu_s_per_particle_time"]
    rows = []
    for i, st in enumerate(settings):
        runs = results[(part, i)]
        cost = cost_of(runs, results.get(("cal-" + part, i), []))
        row = dict(st)
        row.update({"label": label(st), "dt": st["tc"] / st["spc"] if st["engine"] == "dem" else None,
                    "window": st["t_end"] - st["t_equil"], "n": runs[0]["n"],
                    **cost, "cost_relative_to_ed": cost["cpu_s_per_particle_time"] / ed_cost,
                    "cpu_seconds_total": float(sum(r["cpu seconds"] for r in runs))})
        for key in list(SCALARS) + list(extra_keys):
            m, e = mean_and_error(runs, key)
            row[key] = {"mean": float(m), "error": float(e)}
            if i > 0:
                d, de = relative_difference(runs, ed_runs, key)
                row[key].update({"diff": float(d), "diff_error": float(de)})
        if i > 0 and part == "tall":
            row["profiles"] = {}
            for name in PROFILES:
                z2, expected, bins = profile_mean_z2(runs, ed_runs, name)
                dm, de = mean_and_error(runs, name)
                row["profiles"][name] = {"mean_z2": z2, "expected_if_equal": expected, "bins": bins,
                                         "dem": dm.tolist(), "dem_error": de.tolist()}
        rows.append(row)
    if part == "tall":
        em = {name: mean_and_error(ed_runs, name) for name in PROFILES}
        rows[0]["profiles"] = {name: {"ed": em[name][0].tolist(), "ed_error": em[name][1].tolist()} for name in PROFILES}
        rows[0]["profiles"]["y"] = ed_runs[0]["y"].tolist()
    return rows


def fits_for(rows, results, part="tall", keys=SCALARS, models=("linear", "quadratic")):
    """Fits of the spc-20 t_c sweep of one part, per observable, with crossings of 1%."""
    sweep = [(i, r) for i, r in enumerate(rows) if r["engine"] == "dem" and r["spc"] == 20]
    ed_runs = results[(part, 0)]
    out = {}
    for key in keys:
        e_mean, e_err = mean_and_error(ed_runs, key)
        t = np.array([r["tc"] for _, r in sweep])
        dm = np.array([mean_and_error(results[(part, i)], key) for i, _ in sweep])  # (m, 2)
        d = dm[:, 0] / e_mean - 1
        g = dm[:, 0] / e_mean ** 2 * e_err  # ED's error, common to every point
        cov = np.diag((dm[:, 1] / e_mean) ** 2) + np.outer(g, g)
        res = {}
        lin = t <= LINEAR_TC_MAX
        if lin.sum() >= 2 and "linear" in models:
            res["linear"] = gls(t[lin], d[lin], cov[np.ix_(lin, lin)], [1])
        if len(t) >= 3 and "quadratic" in models:
            res["quadratic"] = gls(t, d, cov, [1, 2])
        chosen = None
        for name in ("linear", "quadratic"):
            if name in res and (res[name]["p_value"] is None or res[name]["p_value"] >= 0.05):
                chosen = name
                break
        if chosen is None and res:
            chosen = "quadratic" if "quadratic" in res else "linear"
        for name, f in res.items():
            f["crossing"] = crossing(f)
        out[key] = {"fits": res, "chosen": chosen}
    return out


def recommend(rows, fits, scene_rows):
    """Cheapest setting within 1% on p_xx and T, by the measurement and by the fit.

    By the measurement: |diff| + 2 sigma <= 1% for both. By the fit: |fit| + 2 sigma of the
    fit <= 1% for both, for the 20-steps-per-contact sweep the fit describes (a setting of
    other steps per contact is not covered: the steps-per-contact sweep only bounds their
    effect to its own error bars). With the scene: the fit's choice, provided the
    phase-separating scene's dense-phase density agrees with ED within 2 sigma at every
    measured t_c up to the first one at or above the choice's.
    """
    keys = ["pxx", "mean temperature"]
    spc20 = {r["tc"]: r for r in rows if r["engine"] == "dem" and r["spc"] == 20}

    def fit_bound(tc):
        worst = 0.0
        for k in keys:
            if not fits[k]["chosen"]:
                return None
            m, e = predict(fits[k]["fits"][fits[k]["chosen"]], tc)
            worst = max(worst, abs(m[0]) + 2 * e[0])
        return worst

    for r in rows:
        if r["engine"] != "dem":
            continue
        r["within_1pc_measured"] = all(abs(r[k]["diff"]) + 2 * r[k]["diff_error"] <= TARGET for k in keys)
        r["fit_bound_95"] = fit_bound(r["tc"]) if r["spc"] == 20 else None
        r["within_1pc_fit"] = r["fit_bound_95"] is not None and r["fit_bound_95"] <= TARGET
        ref = spc20.get(r["tc"])
        if r["spc"] != 20 and ref is not None:
            r["difference_from_20_steps"] = {k: {"diff": (r[k]["mean"] - ref[k]["mean"]) / ref[k]["mean"],
                                                 "error": math.hypot(r[k]["error"], ref[k]["error"]) / ref[k]["mean"]}
                                             for k in keys}
    dem = [r for r in rows if r["engine"] == "dem"]

    def cheapest(cond):
        return min((r for r in dem if cond(r)), key=lambda r: r["cpu_s_per_particle_time"], default=None)
    by_meas = cheapest(lambda r: r["within_1pc_measured"])
    by_fit = cheapest(lambda r: r["within_1pc_fit"])
    default = spc20.get(0.01)
    scene_ok = {r["tc"]: abs(r["dense density"]["diff"]) <= 2 * r["dense density"]["diff_error"]
                for r in scene_rows if r["engine"] == "dem"}

    def scene_supports(r):
        longer = [tc for tc in scene_ok if tc >= r["tc"]]
        return bool(longer) and all(ok for tc, ok in scene_ok.items() if tc <= min(longer))
    with_scene = cheapest(lambda r: r["within_1pc_fit"] and scene_supports(r))
    # The largest t_c the fits allow (|fit| + 2 sigma <= 1% for p_xx and T), and its cost.
    bounds = [fits[k]["fits"][fits[k]["chosen"]]["crossing"]["tc_lower_95"] for k in keys if fits[k]["chosen"]]
    tc_max = min(bounds) if len(bounds) == len(keys) else None

    def brief(r):
        return None if r is None else {"tc": r["tc"], "spc": r["spc"], "dt": r["dt"],
                                       "cost_relative_to_ed": r["cost_relative_to_ed"],
                                       "cpu_s_per_particle_time": r["cpu_s_per_particle_time"],
                                       "cost_relative_to_default": (r["cpu_s_per_particle_time"] /
                                                                    default["cpu_s_per_particle_time"]
                                                                    if default else None)}
    return {"by_measurement": brief(by_meas), "by_fit": brief(by_fit), "with_scene": brief(with_scene),
            "current_default": brief(default), "largest_tc_within_1pc_by_fit_95": tc_max,
            "scene_dense_density_agrees": {f"{k:g}": v for k, v in scene_ok.items()}}


# ------------------------------------------------------------------------ output
def pct(v, key):
    x = v.get(key)
    if x is None or "diff" not in x:
        return f"{'ref':>14s}"
    return f"{100 * x['diff']:+6.2f} ± {100 * x['diff_error']:4.2f} "


def print_table(rows, title, keys, names):
    print(f"\n{title}")
    head = f"{'engine':6s} {'t_c':>6s} {'spc':>4s} {'dt':>8s} {'seeds':>5s} {'window':>6s} "
    head += " ".join(f"{n:>14s}" for n in names)
    if "profiles" in rows[-1]:
        head += f" {'z2 n/Tx/Ty':>15s}"
    head += f" {'CPU s/(N t)':>11s} {'x ED':>6s} {'wall s/t':>9s}"
    print(head)
    for r in rows:
        dem = r["engine"] == "dem"
        dt = f"{r['dt']:.2e}" if dem else "-"
        line = (f"{r['engine']:6s} {r['tc'] if dem else '-':>6} {r['spc'] if dem else '-':>4} "
                f"{dt:>8s} {r['seeds']:5d} {r['window']:6d} ")
        line += " ".join(pct(r, k) for k in keys)
        if "profiles" in rows[-1]:
            z = "/".join(f"{r['profiles'][p]['mean_z2']:.1f}" for p in PROFILES) if dem else "-"
            line += f" {z:>15s}"
        line += f" {r['cpu_s_per_particle_time']:11.3e} {r['cost_relative_to_ed']:6.1f} {r['wall_s_per_time_unit']:9.2e}"
        print(line)


def print_fits(fits, cost_model, ed_cost):
    for key, fk in fits.items():
        for name, f in fk["fits"].items():
            terms = " + ".join(f"({100 * b:+.3g} ± {100 * e:.2g})% t_c^{pw}" for b, e, pw in
                               zip(f["params"], f["param_errors"], f["powers"]))
            pv = "-" if f["p_value"] is None else f"{f['p_value']:.3f}"
            mark = " <- used" if name == fk["chosen"] else ""
            print(f"  {SHORT.get(key, key):13s} {name:9s} over t_c {f['tc_range'][0]:g}-{f['tc_range'][1]:g}: "
                  f"diff = {terms}; chi2 = {f['chi2']:.2f} / {f['dof']} (p = {pv}){mark}")
            c = f["crossing"]
            cost = "" if cost_model is None or not np.isfinite(c["tc"]) else \
                f", cost {cost_at(cost_model, c['tc']) / ed_cost:.1f}x ED"
            print(f"  {'':13s} |diff| = 1% at {describe_crossing(c)}{cost}")


def describe_crossing(c):
    def f(x):
        return ">1" if not np.isfinite(x) else f"{x:.3g}"
    return f"t_c = {f(c['tc'])} (68%: {f(c['tc_low'])} to {f(c['tc_high'])}; 95% lower bound {f(c['tc_lower_95'])})"


def plot(path, rows, fits, cost_model, ed_cost, scene_rows, rec, quick):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    dem = [r for r in rows if r["engine"] == "dem"]
    sweep = sorted((r for r in dem if r["spc"] == 20), key=lambda r: r["tc"])
    spcs = [r for r in dem if r["spc"] != 20]
    fig, ax = plt.subplots(2, 3, figsize=(16, 9.5))
    tc_lo = min(r["tc"] for r in dem)
    tgrid = np.geomspace(tc_lo / 1.5, max(r["tc"] for r in dem) * 1.5, 200)
    cgrid = cost_at(cost_model, tgrid) / ed_cost
    for a, key in zip(ax[0], SCALARS):
        spc_tc = ", ".join(sorted({f"{r['tc']:g}" for r in spcs}))
        for group, marker, lab in ((sweep, "o", "t_c sweep, 20 steps/contact (t_c labelled)"),
                                   (spcs, "s", f"steps/contact sweep at t_c {spc_tc} (labelled)")):
            if not group:
                continue
            x = [r["cost_relative_to_ed"] for r in group]
            y = [100 * r[key]["diff"] for r in group]
            e = [100 * r[key]["diff_error"] for r in group]
            a.errorbar(x, y, e, fmt=marker, capsize=3, label=lab)
            for r, xi, yi in zip(group, x, y):
                a.annotate(f"{r['tc']:g}" if r["spc"] == 20 else f"{r['spc']:g} st.", (xi, yi), fontsize=7,
                           xytext=(4, 4), textcoords="offset points")
        fk = fits[key]
        if fk["chosen"]:
            f = fk["fits"][fk["chosen"]]
            m, e = predict(f, tgrid)
            a.plot(cgrid, 100 * m, "C2-", lw=1, label=f"fit ({fk['chosen']}), against cost model")
            a.fill_between(cgrid, 100 * (m - e), 100 * (m + e), color="C2", alpha=0.2)
            c = f["crossing"]
            if np.isfinite(c["tc"]):
                xc = cost_at(cost_model, c["tc"]) / ed_cost
                a.axvline(xc, color="C3", ls=":", lw=1)
                a.annotate(f"fit reaches 1% at t_c = {c['tc']:.2g}\n(cost {xc:.1f}x ED)", (xc, 0), color="C3",
                           fontsize=8, xytext=(5, -40), textcoords="offset points")
        a.axhspan(-100 * TARGET, 100 * TARGET, color="gray", alpha=0.12, label="within 1%")
        a.axhline(0, color="k", lw=0.6)
        a.plot([1], [0], "k*", ms=12, label="ED (reference, exact)")
        a.set(xscale="log", xlabel="CPU cost relative to ED (per particle per time unit)",
              ylabel="DEM - ED [% of ED]", title=f"{key}, tall box")
        if key == SCALARS[0]:
            a.legend(fontsize=7, loc="upper right")
    # Pareto front: the 95% bound on the worse of p_xx and T against cost.
    a = ax[1, 0]
    pts = sorted(((r["cost_relative_to_ed"],
                   100 * max(abs(r[k]["diff"]) + 2 * r[k]["diff_error"] for k in ("pxx", "mean temperature")), r)
                  for r in dem), key=lambda p: p[0])
    for x, y, r in pts:
        a.plot(x, y, "o" if r["spc"] == 20 else "s", color="C0" if r["spc"] == 20 else "C1")
        a.annotate(f"{r['tc']:g}/{r['spc']:g}", (x, y), fontsize=7, xytext=(4, 2), textcoords="offset points")
    front, best = [], float("inf")
    for x, y, r in pts:
        if y < best:
            front.append((x, y))
            best = y
    if front:
        fx, fy = zip(*front)
        a.step(fx, fy, "C0-", where="post", lw=1, label="Pareto front (measured, 95% bound)")
    if all(fits[k]["chosen"] for k in ("pxx", "mean temperature")):
        pred = np.max([np.abs(predict(fits[k]["fits"][fits[k]["chosen"]], tgrid)[0]) for k in ("pxx", "mean temperature")],
                      axis=0)
        a.plot(cgrid, 100 * pred, "C2-", lw=1, label="fit: max(|p_xx|, |T|) difference")
    a.axhline(100 * TARGET, color="C3", ls="--", lw=1, label="1%")
    a.axvline(1, color="k", ls="-", lw=0.8, label="ED cost")
    a.set(xscale="log", yscale="log", xlabel="CPU cost relative to ED", ylabel="max over p_xx, T of |diff| + 2 sigma [%]",
          title="error against cost (tall box)")
    a.legend(fontsize=7)
    # Differences against t_c with the fits.
    a = ax[1, 1]
    for key, col in (("pxx", "C0"), ("mean temperature", "C1"), ("collision rate per particle", "C4")):
        t = np.array([r["tc"] for r in sweep])
        a.errorbar(t, [100 * r[key]["diff"] for r in sweep], [100 * r[key]["diff_error"] for r in sweep],
                   fmt="o", color=col, capsize=3, label=SHORT[key])
        for name, ls in (("linear", "-"), ("quadratic", "--")):
            f = fits[key]["fits"].get(name)
            if f is None:
                continue
            tt = tgrid if name == "quadratic" else tgrid[tgrid <= LINEAR_TC_MAX * 1.5]
            a.plot(tt, 100 * predict(f, tt)[0], ls, color=col, lw=1,
                   label=f"{SHORT[key]} {name}: chi2 {f['chi2']:.1f}/{f['dof']}")
        f = fits[key]["fits"].get(fits[key]["chosen"]) if fits[key]["chosen"] else None
        if f is not None and key != "collision rate per particle" and np.isfinite(f["crossing"]["tc"]):
            c = f["crossing"]
            sign = np.sign(predict(f, c["tc"])[0][0])
            hi = min(c["tc_high"], tgrid[-1])
            a.errorbar([c["tc"]], [100 * TARGET * sign], xerr=[[c["tc"] - c["tc_low"]], [hi - c["tc"]]], fmt="D", ms=8,
                       color=col, mfc="white", capsize=4)
    a.axhspan(-100 * TARGET, 100 * TARGET, color="gray", alpha=0.12)
    a.axhline(0, color="k", lw=0.6)
    a.set(xscale="log", xlabel="contact time t_c (20 steps per contact)", ylabel="DEM - ED [%]",
          title="differences against t_c, fits, 1% crossings (diamonds)")
    a.legend(fontsize=6, ncol=2)
    # The phase-separating scene.
    a = ax[1, 2]
    sdem = [r for r in scene_rows if r["engine"] == "dem"]
    for j, (key, col) in enumerate((("dense density", "C0"), ("contrast", "C5"), ("pxx", "C1"),
                                    ("mean temperature", "C2"))):
        x = np.array([r["cost_relative_to_ed"] for r in sdem]) * (1 + 0.03 * (j - 1.5))
        a.errorbar(x, [100 * r[key]["diff"] for r in sdem], [100 * r[key]["diff_error"] for r in sdem], fmt="o",
                   color=col, capsize=3, label=key)
        if j == 0:
            for r, xi in zip(sdem, x):
                a.annotate(f"t_c {r['tc']:g}", (xi, 100 * r[key]["diff"]), fontsize=7, xytext=(4, 4),
                           textcoords="offset points")
    a.axhspan(-100 * TARGET, 100 * TARGET, color="gray", alpha=0.12)
    a.axhline(0, color="k", lw=0.6)
    a.plot([1], [0], "k*", ms=12)
    s = SCENE
    a.set(xscale="log", xlabel="CPU cost relative to ED (this scene)", ylabel="DEM - ED [%]",
          title=f"phase separating: Lx {s['lx']}, Ly {s['ly']}, n0 {s['n0']}, q {s['q']}")
    a.legend(fontsize=7)
    r = rec["with_scene"] or rec["by_fit"]
    sub = f"recommended: t_c {r['tc']:g}, {r['spc']:g} steps/contact ({r['cost_relative_to_ed']:.1f}x ED)" if r else \
        "no setting shown within 1%"
    fig.suptitle(f"DEM accuracy against cost, ED reference{' (QUICK smoke test: not a measurement)' if quick else ''}; "
                 + sub)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def machine():
    model = ""
    try:
        with open("/proc/cpuinfo") as fh:
            model = next((l.split(":", 1)[1].strip() for l in fh if l.startswith("model name")), "")
    except OSError:
        pass
    return {"cpu": model, "cores": os.cpu_count(), "python": platform.python_version()}


def git_commit(path):
    try:
        return subprocess.run(["git", "-C", path, "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("bin", help="directory holding shaker-box")
    p.add_argument("out", help="output directory")
    p.add_argument("--quick", action="store_true", help="a smoke test of the pipeline (~1 min), not a measurement")
    p.add_argument("--jobs", type=int, default=2, help="runs at a time (each run is serial)")
    p.add_argument("--contact-law", "--contact-model", dest="contact_law", default="linear",
                   type=lambda v: "linear" if v == "plain" else v, choices=["linear", "matched", "hertz"],
                   help="the DEM's contact law (shaker-box --contact-law); the sweep's t_c suit each")
    args = p.parse_args()
    start = time.time()
    box = os.path.join(args.bin, "shaker-box")
    run_dir = os.path.join(args.out, "runs-quick" if args.quick else "runs")
    os.makedirs(run_dir, exist_ok=True)
    tall, scene, calibration = plans(args.quick, args.contact_law)
    results = run_all(box, run_dir, args.jobs, tall, scene, calibration)

    rows = analyse_part(tall, results, "tall")
    scene_rows = analyse_part(scene, results, "scene", ("dense density", "dilute density", "contrast"))
    fits = fits_for(rows, results)
    scene_fits = fits_for(scene_rows, results, "scene", ["pxx", "mean temperature", "dense density"], ("linear",))
    sweep = [r for r in rows if r["engine"] == "dem" and r["spc"] == 20]
    cost_model = fit_cost([r["tc"] for r in sweep], [r["cpu_s_per_particle_time"] for r in sweep])
    ed_cost = rows[0]["cpu_s_per_particle_time"]
    for key in fits:
        for f in fits[key]["fits"].values():
            c = f["crossing"]
            for q in ("tc", "tc_low", "tc_high", "tc_lower_95"):
                c["cost_relative_to_ed_at_" + q] = (cost_at(cost_model, c[q]) / ed_cost) if np.isfinite(c[q]) else None
    rec = recommend(rows, fits, scene_rows)

    print_table(rows, f"Tall box Lx {TALL['lx']}, Ly {TALL['ly']}, n0 {TALL['n0']}, q {TALL['q']} (N = {rows[0]['n']}); "
                "DEM - ED in % of ED, +- combined standard error; both engines serial",
                SCALARS, ["dp_xx%", "dT%", "dcoll%"])
    print("  z2 n/Tx/Ty: mean z^2 over profile bins (equal profiles: nu / (nu - 2), nu = DEM seeds - 1)")
    print("\nFits of the t_c sweep at 20 steps per contact (GLS, ED's error common to all points; parameter "
          "errors inflated by sqrt(chi2/dof) where that exceeds 1)\n  crossing: |fit| = 1%; 68% interval: where "
          "|fit| + sigma and |fit| - sigma reach 1%; 95% bound: where |fit| + 2 sigma does")
    print_fits(fits, cost_model, ed_cost)
    print(f"  cost model (20 steps per contact): CPU s per particle per time unit = {cost_model[0]:.3g} + "
          f"{cost_model[1]:.3g} / t_c; ED: {ed_cost:.3g}")

    print_table(scene_rows, f"Phase-separating scene Lx {SCENE['lx']}, Ly {SCENE['ly']}, n0 {SCENE['n0']}, "
                f"q {SCENE['q']} (N = {scene_rows[0]['n']}), late window t >= {scene[0]['t_equil']}",
                ["dense density", "contrast", "pxx", "mean temperature"], ["d dense%", "d contrast%", "dp_xx%", "dT%"])
    for r in scene_rows:
        print(f"  {r['label']:14s} dense density {r['dense density']['mean']:.4f} ± {r['dense density']['error']:.4f} n0,"
              f" dilute {r['dilute density']['mean']:.4f} ± {r['dilute density']['error']:.4f} n0, "
              f"contrast {r['contrast']['mean']:.4f} ± {r['contrast']['error']:.4f}")
    print("  linear fits through the origin over the scene's t_c:")
    print_fits(scene_fits, None, None)

    print("\nCost: CPU s per particle per time unit, calibration (least of the interleaved rounds) against the mean "
          "of the accuracy runs")
    for r in rows + scene_rows:
        print(f"  {('tall ' if r in rows else 'scene ') + r['label']:22s} {r['cpu_s_per_particle_time']:.3e} "
              f"(rounds spread {100 * r['calibration_spread']:.0f}%)   accuracy runs {r['cpu_s_per_particle_time_sweep']:.3e}"
              f"   wall s per time unit {r['wall_s_per_time_unit']:.3e}")

    print("\nWithin 1% on p_xx and T: measured |diff| + 2 sigma <= 1%; fit |fit| + 2 sigma <= 1% (20 steps per contact)")
    for r in rows[1:]:
        fb = r["fit_bound_95"]
        line = (f"  {r['label']:16s} measured: {'yes' if r['within_1pc_measured'] else 'no ':3s}   "
                f"fit: {'-' if fb is None else ('yes' if r['within_1pc_fit'] else 'no ')}"
                f"{'' if fb is None else f' (bound {100 * fb:.2f}%)'}")
        if "difference_from_20_steps" in r:
            line += "   against 20 steps per contact: " + ", ".join(
                f"{SHORT[k]} {100 * v['diff']:+.2f} ± {100 * v['error']:.2f}%" for k, v in r["difference_from_20_steps"].items())
        print(line)

    def say(name, r):
        if r is None:
            return f"{name}: none"
        rel = r["cost_relative_to_default"]
        return (f"{name}: t_c = {r['tc']:g}, {r['spc']:g} steps per contact (dt = {r['dt']:.3g}), "
                f"{r['cost_relative_to_ed']:.1f}x ED{'' if rel is None else f', {rel:.2f}x t_c 0.01 at 20 steps'}")
    print("\nRecommendation")
    for name, k in (("cheapest within 1% by measurement", "by_measurement"), ("cheapest within 1% by the fit", "by_fit"),
                    ("the same, the phase-separating scene agreeing", "with_scene"),
                    ("the default measured against (t_c 0.01, 20 steps per contact)", "current_default")):
        print("  " + say(name, rec[k]))
    tmax = rec["largest_tc_within_1pc_by_fit_95"]
    if tmax is not None:
        print(f"  the fits keep p_xx and T within 1% (95%) up to t_c = {tmax:.3g} at 20 steps per contact "
              f"({cost_at(cost_model, tmax) / ed_cost:.1f}x ED)")
    print(f"  scene: dense-phase density agrees with ED within 2 sigma at t_c = {rec['scene_dense_density_agrees']}")

    elapsed = time.time() - start
    cpu_total = sum(v["cpu seconds"] for runs in results.values() for v in runs)
    doc = {"description": __doc__.split("\n")[0], "quick": args.quick, "command": " ".join(sys.argv),
           "contact_law": args.contact_law,
           "git_commit": git_commit(os.path.dirname(os.path.abspath(__file__))), "machine": machine(),
           "jobs": args.jobs, "elapsed_wall_s_this_invocation": elapsed, "cpu_seconds_of_runs": cpu_total,
           "reused_runs": sum(bool(v["reused"]) for runs in results.values() for v in runs),
           "target": TARGET, "tall_box": {"flags": TALL, "settings": rows},
           "fits": fits, "calibration": calibration,
           "cost_model": {"form": "c0 + c1 / t_c (20 steps per contact)", "c0": cost_model[0], "c1": cost_model[1],
                          "ed": ed_cost},
           "phase_scene": {"flags": SCENE, "observable": "dense density: mean over t >= t_equil of the mean of the "
                           "densest quarter of rho(x) bins (width 4), over n0", "settings": scene_rows,
                           "fits": scene_fits},
           "recommendation": rec}
    # Written beside its name and renamed: an earlier result is never replaced by a partial one.
    path = os.path.join(args.out, "accuracy_cost.json")
    with open(path + ".partial", "w") as fh:
        json.dump(doc, fh, indent=1, default=lambda o: o.item() if hasattr(o, "item") else str(o))
    os.replace(path + ".partial", path)
    plot(os.path.join(args.out, "accuracy_cost.png"), rows, fits, cost_model, ed_cost, scene_rows, rec, args.quick)
    print(f"\nwrote {args.out}/accuracy_cost.json and accuracy_cost.png; {elapsed / 60:.1f} min wall, "
          f"{cpu_total / 60:.1f} CPU min in runs")
    return 0


if __name__ == "__main__":
    sys.exit(main())

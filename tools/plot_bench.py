#!/usr/bin/python3
"""Plots and tabulates one benchmark-suite run (the directory tools/bench writes).

Reads the JSON reports there (throughput, density, ed, ed_density, effects, neighbors,
peer, lammps_like, cost-*, scenes, and accuracy/ if present), writes scaling.png, density.png,
effects.png, neighbors.png, peer.png and report.md beside them. Missing reports are
skipped.

Usage: /usr/bin/python3 tools/plot_bench.py RESULTS_DIR
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402



def contact_law_of(parameters):
    """The DEM's contact law a report names: contact_law, or an older report's contact_model (plain: linear)."""
    if "contact_law" in parameters:
        return parameters["contact_law"]
    model = parameters.get("contact_model", "plain")
    return "linear" if model == "plain" else model

def load(d, name):
    path = os.path.join(d, name + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def g(x, digits=3):
    return f"{x:.{digits}g}"


def weak_scaling(rep, threads):
    """(N from, N to, relative change) of particle-steps/s from the first N in [1e4, 1e5) to
    the largest N >= 1e6 at this thread count, or None."""
    by = {(r["n"], r["threads"]): r["particle_steps_per_s"] for r in rep["results"]}
    ns = sorted({r["n"] for r in rep["results"]})
    small = [n for n in ns if 1e4 <= n < 1e5 and (n, threads) in by]
    large = [n for n in ns if n >= 1e6 and (n, threads) in by]
    if not small or not large:
        return None
    return small[0], large[-1], by[(large[-1], threads)] / by[(small[0], threads)] - 1


def throughput_section(rep, d, md):
    res = rep["results"]
    ns = sorted({r["n"] for r in res})
    threads = sorted({r["threads"] for r in res})
    md.append("## DEM throughput: weak scaling in N, strong scaling in threads\n")
    md.append(table(["N", "threads", "particle-steps/s", "collisions/s", "wall s per time unit", "efficiency",
                     "bytes/disk"],
                    [[r["n"], r["threads"], g(r["particle_steps_per_s"]), g(r["collisions_per_s"]),
                      g(r["wall_seconds_per_time_unit"]), f"{r['efficiency']:.2f}", f"{r['bytes_per_disk']:.0f}"]
                     for r in res]))
    by = {(r["n"], r["threads"]): r for r in res}
    for t in threads:
        w = weak_scaling(rep, t)
        if w:
            md.append(f"- {t} thread(s): throughput per disk changes by {100 * w[2]:+.0f}% from N = "
                      f"{w[0]} to {w[1]} (target: within 20%).\n")
    for n in ns:
        if n >= 1e5 and (n, threads[-1]) in by and len(threads) > 1:
            md.append(f"- Parallel efficiency at N = {n}, {threads[-1]} threads: "
                      f"{by[(n, threads[-1])]['efficiency']:.2f} (target at 2 threads, N = 153600: 0.90).\n")
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4))
    for t in threads:
        pts = [(n, by[(n, t)]["particle_steps_per_s"]) for n in ns if (n, t) in by]
        ax1.plot(*zip(*pts), "o-", label=f"{t} thread(s)")
    ax1.set(xscale="log", xlabel="N", ylabel="particle-steps/s", title="weak scaling (Lx grows with N)")
    ax1.set_ylim(bottom=0)
    ax1.legend()
    for n in ns:
        pts = [(t, by[(n, t)]["efficiency"]) for t in threads if (n, t) in by]
        ax2.plot(*zip(*pts), "o-", label=f"N = {n}")
    ax2.axhline(0.9, color="grey", ls=":")
    ax2.set(xlabel="threads", ylabel="parallel efficiency", title="strong scaling", ylim=(0, 1.1))
    ax2.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "scaling.png"), dpi=120)
    md.append("\n![scaling](scaling.png)\n")


def density_section(dem, ed, d, md):
    md.append("## Cost against density (N = 15360): DEM and event-driven reference\n")
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4))
    if dem:
        res = dem["results"]
        for t in sorted({r["threads"] for r in res}):
            pts = sorted((r["n0"], r["wall_seconds_per_time_unit"] / r["n"]) for r in res if r["threads"] == t)
            ax.plot(*zip(*pts), "o-", label=f"DEM, {t} thread(s)")
        rows += [["DEM", r["n0"], r["threads"], g(r["particle_steps_per_s"]), g(r["collisions_per_s"]),
                  g(r["wall_seconds_per_time_unit"] / r["n"])] for r in res]
    if ed:
        res = ed["results"]
        pts = sorted((r["n0"], r["wall_seconds_per_time_unit"] / r["n"]) for r in res)
        ax.plot(*zip(*pts), "s-", label="event-driven (serial)")
        rows += [["ED", r["n0"], 1, "", g(r["collisions_per_s"]), g(r["wall_seconds_per_time_unit"] / r["n"])]
                 for r in res]
    md.append(table(["engine", "n0", "threads", "particle-steps/s", "collisions/s",
                     "wall s per disk per time unit"], rows))
    ax.set(yscale="log", xlabel="n0", ylabel="wall s per disk per unit time", title="cost against density")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "density.png"), dpi=120)
    md.append("\n![density](density.png)\n")


def ed_section(rep, md):
    md.append("## Event-driven reference (serial), paper's scene\n")
    md.append(table(["N", "n0", "schedule", "collisions/s", "events/s", "wall s per time unit", "bytes/disk"],
                    [[r["n"], r["n0"], r.get("schedule", "calendar"), g(r["collisions_per_s"]), g(r["events_per_s"]),
                      g(r["wall_seconds_per_time_unit"]), f"{r['bytes_per_disk']:.0f}"] for r in rep["results"]]))


def effects_section(rep, d, md):
    res = rep["results"]
    p = rep["parameters"]
    md.append(f"## Effect costs (N = {p['n']}, {p['threads']} thread(s), {p['repeats']} repeats)\n")
    md.append(table(["scene", "particle-steps/s", "throughput vs bare", "range over repeats", "step cost added"],
                    [[r["scene"], g(r["particle_steps_per_s"]), f"{r['throughput_vs_bare']:.3f}",
                      f"{min(r['throughput_vs_bare_all']):.3f} - {max(r['throughput_vs_bare_all']):.3f}",
                      f"{100 * r['step_cost_added']:+.1f}%"] for r in res]))
    md.append("\nThe last row is the bare scene in a program built without any effect's code; the step cost "
              "it adds is measured against the first row.\n")
    fig, ax = plt.subplots(figsize=(7, 4))
    names = [r["scene"] for r in res][::-1]
    ax.barh(names, [r["throughput_vs_bare"] for r in res][::-1])
    ax.axvline(1, color="grey", ls=":")
    ax.set(xlabel="throughput relative to the bare scene", xlim=(0.5, 1.1))
    fig.tight_layout()
    fig.savefig(os.path.join(d, "effects.png"), dpi=120)
    md.append("\n![effects](effects.png)\n")


def neighbors_section(rep, d, md):
    res = rep["results"]
    dens = sorted({r["n0"] for r in res})
    md.append("## Neighbor lists: builders and skins\n")
    best = []
    fig, axes = plt.subplots(1, len(dens), figsize=(4 * len(dens), 3.6), squeeze=False)
    for ax, n0 in zip(axes[0], dens):
        for b in ("cells", "kd-tree"):
            mine = [r for r in res if r["n0"] == n0 and r["builder"] == b]
            pts = sorted((r["skin"], r["particle_steps_per_s"]) for r in mine if not r.get("adapted"))
            adapted = [r for r in mine if r.get("adapted")]
            if pts:
                line, = ax.plot(*zip(*pts), "o-", label=b)
                top = max(pts, key=lambda p: p[1])
                row = [n0, b, top[0], g(top[1]), "", ""]
                if adapted:
                    a = adapted[0]
                    ax.plot([a["skin"]], [a["particle_steps_per_s"]], "*", ms=12, color=line.get_color(),
                            label=f"{b}, adapted")
                    row[4:] = [f"{a['skin']:.2f}", f"{a['particle_steps_per_s'] / top[1]:.2f}"]
                best.append(row)
        ax.set(title=f"n0 = {n0}", xlabel="skin", ylabel="particle-steps/s")
        ax.set_ylim(bottom=0)
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "neighbors.png"), dpi=120)
    md.append(table(["n0", "builder", "skin", "adapted", "particle-steps/s", "steps per build",
                     "ns per disk per build", "list entries per disk"],
                    [[r["n0"], r["builder"], r["skin"], "yes" if r.get("adapted") else "no",
                      g(r["particle_steps_per_s"]), f"{r['steps_per_build']:.0f}",
                      f"{r['build_ns_per_disk']:.0f}", f"{r['entries_per_disk']:.2f}"] for r in res]))
    md.append("\nFastest fixed skin per density and builder, and the adapted skin (from the default) against it:\n\n")
    md.append(table(["n0", "builder", "best skin", "particle-steps/s", "adapted skin", "adapted / best"], best))
    md.append("\n![neighbors](neighbors.png)\n")


# The peer runs of tools/bench: the default setting, the LAMMPS-like one, the same from a fresh start.
PEER_RUNS = ("peer", "peer_lammps_like", "peer_fresh")


def peer_setting(p):
    """A peer run's start and contact setting, from its report's parameters."""
    start = "fresh start" if p.get("fresh_start") else "relaxed"
    return f"{start}, t_c = {p['tc']:g}, dt = t_c / {p['steps_per_contact']:g}, skin {p['skin']:g}"


def peer_section(rep, name, d, md):
    p = rep["parameters"]
    res = rep.get("results", [])
    if not res:
        md.append("## Peer: LAMMPS on the same scene\n")
        md.append(p.get("skipped", "not run") + "\n")
        return
    md.append(f"## Peer: LAMMPS on the same scene ({peer_setting(p)})\n")
    md.append(table(["N", "threads / ranks", "shaker particle-steps/s", "LAMMPS (thermal wall)", "LAMMPS (elastic walls)",
                     "shaker / LAMMPS", "LAMMPS Pair / Neigh / Comm / Modify / Other %"],
                    [[r["n"], r["threads"], g(r["shaker_particle_steps_per_s"]), g(r["lammps_particle_steps_per_s"]),
                      g(r["lammps_elastic_particle_steps_per_s"]), f"{r['ratio']:.1f}",
                      " / ".join(f"{100 * r['lammps_' + k + '_share']:.0f}"
                                 for k in ("Pair", "Neigh", "Comm", "Modify", "Other"))] for r in res]))
    md.append("\nTargets: at least 10x LAMMPS at 1 thread / rank, 8x at 2.\n")
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.bar([f"N={r['n']}\n{r['threads']} thr/rank" for r in res], [r["ratio"] for r in res])
    ax.axhline(10, color="grey", ls=":", label="target at 1 (10x)")
    ax.axhline(8, color="grey", ls="--", label="target at 2 (8x)")
    ax.set(ylabel="shaker / LAMMPS particle-steps/s")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, name + ".png"), dpi=120)
    md.append(f"\n![{name}]({name}.png)\n")


def ratio_of_threads(rep, n):
    """particle-steps/s at the most threads over one thread at N = n, or None."""
    by = {(r["n"], r["threads"]): r["particle_steps_per_s"] for r in rep["results"]}
    threads = sorted(t for (m, t) in by if m == n)
    if len(threads) < 2 or threads[0] != 1:
        return None
    return threads[-1], by[(n, threads[-1])] / by[(n, 1)]


def calendar_rows(ed):
    """The event-driven rows of the engine's own schedule (shaker-bench-ed --schedule adds the heap's)."""
    return [r for r in ed["results"] if r.get("schedule", "calendar") == "calendar"]


def targets_section(reports, md):
    """The speed targets' rows, each a ratio measured within this run."""
    rows = []
    tp = reports["throughput"]
    if tp:
        for n, target in ((15360, 1.7), (153600, 1.85)):
            r = ratio_of_threads(tp, n)
            if r:
                rows.append([f"DEM, relaxed paper scene, N = {n}: {r[0]} threads / 1", f"{r[1]:.2f}", f">= {target}"])
        w = weak_scaling(tp, 1)
        if w:
            rows.append([f"DEM, 1 thread, N = {w[0]} -> {w[1]}", f"{100 * w[2]:+.0f}%", "within 20%"])
    ll = reports["lammps_like"]
    if ll:
        for n in sorted({r["n"] for r in ll["results"]}):
            r = ratio_of_threads(ll, n)
            if r:
                rows.append([f"DEM at t_c = {ll['parameters']['tc']:g}, dt = t_c / {ll['parameters']['steps_per_contact']:g},"
                             f" N = {n}: {r[0]} threads / 1", f"{r[1]:.2f}", ">= 1.7"])
    for name in PEER_RUNS:
        peer = reports[name]
        if peer and peer.get("results"):
            for r in peer["results"]:
                rows.append([f"shaker / LAMMPS, {peer_setting(peer['parameters'])}, N = {r['n']}, "
                             f"{r['threads']} thread(s) / rank(s)", f"{r['ratio']:.1f}",
                             ">= 10" if r["threads"] == 1 else ">= 8"])
    ed = reports["ed"]
    if ed:
        for r in calendar_rows(ed):
            rows.append([f"event-driven engine, N = {r['n']}, n0 = {r['n0']:g}: collisions/s", g(r["collisions_per_s"]),
                         "2.5x the engine of commit 4638987, a ratio measured beside that build (bench/README.md)"])
            if "calendar_over_heap" in r:
                rows.append([f"event-driven engine against itself on an indexed binary heap, N = {r['n']}: "
                             "collisions/s", f"{r['calendar_over_heap']:.2f}", ">= 1.5"])
    sc = reports["scenes"]
    if sc:
        r = sc["results"]
        p = sc["parameters"]
        rows.append([f"paper's Fig. 3 box (N = 153600), event-driven, 1 core, t = 0-{p['ed_span']:g}: wall s per time unit",
                     g(r["paper_box_ed_seconds_per_time_unit"]), "keep (0.035 quiet, 1500 time units)"])
        for k in ("1", "2"):
            rows.append([f"the same box, DEM at its 1% setting, {k} thread(s), t = 0-{p['dem_span']:g}: wall s per "
                         "time unit; per core against the event-driven engine",
                         f"{g(r['paper_box_dem_1pct_seconds_per_time_unit'][k])}; "
                         f"{r['paper_box_dem_1pct_per_core_over_ed'][k]:.2f}x", "<= 2x, moonshot 1x"])
        rows.append([f"shaker-box N = 15360 from a fresh start: 2 threads / 1, {p['rounds']} pair(s)",
                     ", ".join(f"{x:.2f}" for x in r["box_15360_two_threads_over_one"]), ">= 1.7"])
    if not rows:
        return
    md.append("## The speed targets (bench/README.md)\n")
    md.append(table(["figure", "this run", "target"], rows))


def paper_cost_section(d, ed, md):
    """The paper's Fig. 3 run (N = 153600 to t = 1e5) at each measured setting."""
    costs = []
    for f in sorted(os.listdir(d)):
        if f.startswith("cost-") and f.endswith(".json"):
            with open(os.path.join(d, f)) as fh:
                costs.append(json.load(fh))
    if not costs:
        return
    ed_by_n = {r["n"]: r["wall_seconds_per_time_unit"] for r in calendar_rows(ed)} if ed else {}
    rows = []
    for c in costs:
        p = c["parameters"]
        for r in c["results"]:
            hours = r["wall_seconds_per_time_unit"] * 1e5 / 3600
            x_ed = r["wall_seconds_per_time_unit"] / ed_by_n[r["n"]] if r["n"] in ed_by_n else None
            rows.append([f"DEM {contact_law_of(p)}, t_c = {p['tc']:g}, {p['steps_per_contact']:g} steps, "
                         f"skin {p['skin']:g}", r["n"], r["threads"], g(r["wall_seconds_per_time_unit"]), f"{hours:.3g}",
                         "-" if x_ed is None else f"{x_ed:.1f}"])
    for n, s in sorted(ed_by_n.items()):
        rows.append(["event-driven (serial)", n, 1, g(s), f"{s * 1e5 / 3600:.3g}", "1"])
    md.append("## What the paper's runs cost: Fig. 3 (t = 1e5) at the settings within 1% of hard disks\n")
    md.append(table(["engine, setting", "N", "threads", "wall s per time unit", "hours to t = 1e5", "x event-driven"],
                    rows))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    reports = {name: load(d, name) for name in
               ("throughput", "density", "ed", "ed_density", "effects", "neighbors", "lammps_like") + PEER_RUNS
               + ("scenes",)}
    first = next((r for r in reports.values() if r and r.get("machine")), None)
    if first is None:
        sys.exit(f"plot_bench: no benchmark reports in {d}")
    m = first["machine"]
    # What one synchronization between two threads costs (bench/README.md); older reports lack it.
    round_trips = [r["machine"].get("core_round_trip_ns", 0) for r in reports.values() if r]
    round_trips = [t for t in round_trips if t > 0]
    between_cores = (f" A cache line between cores 0 and 1 and back: {min(round_trips):.0f}-{max(round_trips):.0f} ns "
                     "over the benchmarks." if round_trips else "")
    md = ["# shaker benchmark report\n",
          f"Machine: {m['cpu']}, {m['logical_cores']} logical cores, {m['memory']}, {m['os']}.{between_cores} "
          f"Build: shaker {m['shaker_version']} ({m['commit']}), {m['compiler']}, `{m['flags']}`. "
          f"Started {m['date']}. Figures are medians of repeated runs; ratios are taken within one run.\n"]
    targets_section(reports, md)
    paper_cost_section(d, reports["ed"], md)
    if reports["throughput"]:
        throughput_section(reports["throughput"], d, md)
    if reports["density"] or reports["ed_density"]:
        density_section(reports["density"], reports["ed_density"], d, md)
    if reports["ed"]:
        ed_section(reports["ed"], md)
    if reports["effects"]:
        effects_section(reports["effects"], d, md)
    if reports["neighbors"]:
        neighbors_section(reports["neighbors"], d, md)
    for name in PEER_RUNS:
        if reports[name]:
            peer_section(reports[name], name, d, md)
    accuracy_section(d, md)
    with open(os.path.join(d, "report.md"), "w") as f:
        f.write("\n".join(md))
    print(f"plot_bench: wrote {os.path.join(d, 'report.md')}")


def accuracy_section(d, md):
    """The accuracy sweeps (plain and matched contacts), if run: where the mean temperature
    of the tall box reaches 1% of ED's, and its cost."""
    dirs = [(name, os.path.join(d, name)) for name in ("accuracy", "accuracy-matched")
            if os.path.isdir(os.path.join(d, name))]
    if not dirs:
        return
    md.append("## Accuracy against cost\n")
    md.append("| contact model | t_c where mean T reaches 1% of ED (68%) | cost there, x ED | within 1% (95%) up to t_c |")
    md.append("|---|---|---|---|")
    for name, path in dirs:
        j = os.path.join(path, "accuracy_cost.json")
        if not os.path.exists(j):
            continue
        with open(j) as fh:
            doc = json.load(fh)
        fk = doc["fits"]["mean temperature"]
        if not fk["chosen"]:
            md.append(f"| {contact_law_of(doc)} | no fit | - | - |")
            continue
        c = fk["fits"][fk["chosen"]]["crossing"]
        cost = c.get("cost_relative_to_ed_at_tc")

        def tc(v):
            return "> 1" if v is None or v == "inf" or (isinstance(v, float) and not math.isfinite(v)) else f"{v:.3g}"
        md.append(f"| {contact_law_of(doc)} | {tc(c['tc'])} ({tc(c['tc_low'])} to {tc(c['tc_high'])}) | "
                  f"{'-' if cost is None else f'{cost:.1f}'} | {tc(c['tc_lower_95'])} |")
    for name, path in dirs:
        md.append(f"\nSee [{name}/]({name}/) (table, JSON and the Pareto plot).\n")
        for f in sorted(os.listdir(path)):
            if f.endswith(".png"):
                md.append(f"\n![{f}]({name}/{f})\n")


if __name__ == "__main__":
    main()

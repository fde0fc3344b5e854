"""The paper report's numbers, from the runs' records (docs/paper.md).

A record is one small text file per run, `RUNS/<id>.txt`: the exact command, how the run
ended (`end: completed` or `end: stopped at t = T`), the summary lines the executable
printed (`name: value`), and below `# from the run's file` the figures tools/paper read
from the run's HDF5 file (bubbles over time, merges and evaporations). Every number of
the report comes from one of them:

- `results_rows(records)` makes the rows of results.csv: for each figure, engine and
  quantity, the mean over the seeds that have a value and its standard error (empty with
  one seed); `seeds` counts those seeds.
- `tables(records)` makes the report's tables (markdown), which tools/paper writes between
  the markers `<!-- paper:NAME -->` and `<!-- /paper:NAME -->` of docs/paper.md.

Nothing here runs anything or reads HDF5; `derive(h5_path)` (h5py) makes the lines below
`# from the run's file`.
"""
import csv
import io
import math
import os
import re

HEADER = ["figure", "engine", "seeds", "quantity", "value", "error"]
SCENE_QUANTITIES = ["bubble density", "dense density", "nucleation time", "first standing bubble born",
                    "bubbles at end", "dense regions at end",
                    "bubble edge speed", "front speed", "size oscillation period", "size oscillation damping time",
                    "merges", "evaporations", "simulated time", "wall seconds per time unit"]
NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)(?:\s*\+-\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?))?")
RUN_ID = re.compile(r"^(fig3|fig4)-(ed|dem)-seed(\d+)$|^dense-n([0-9.]+)-(ed|dem)-seed(\d+)$|^(fig5|lever|spinodal)-(ed|dem)$")


def number(text):
    """(value, error) of a summary value such as `0.0046 +- 0.0002`, `41200` or
    `none (...)`; nan for what is not a number."""
    m = NUMBER.match(text or "")
    if not m:
        return math.nan, math.nan
    return float(m.group(1)), float(m.group(2)) if m.group(2) else math.nan


def parse_record(text):
    """A record's fields: `command`, `end`, `summary` (name -> text), `derived`
    (name -> text) and `lines` (the summary's other lines, for sweeps)."""
    rec = {"command": "", "end": "", "summary": {}, "derived": {}, "lines": []}
    section = "summary"
    for line in text.splitlines():
        if line.startswith("# from the run's file"):
            section = "derived"
            continue
        if line.startswith("#") or not line.strip():
            continue
        if line.startswith("command: ") and not rec["command"]:
            rec["command"] = line[len("command: "):]
            continue
        if line.startswith("end: ") and not rec["end"]:
            rec["end"] = line[len("end: "):]
            continue
        rec["lines"].append(line)
        if ": " in line and not line.startswith(" "):
            name, value = line.split(": ", 1)
            rec[section].setdefault(name, value)
    return rec


def read_records(folder):
    """id -> parsed record for every RUNS/<id>.txt whose id names a run of the set."""
    records = {}
    if not os.path.isdir(folder):
        return records
    for name in sorted(os.listdir(folder)):
        if name.endswith(".txt") and RUN_ID.match(name[:-4]):
            with open(os.path.join(folder, name)) as f:
                records[name[:-4]] = parse_record(f.read())
    return records


def kind(run_id):
    """(figure, engine, seed, n0) of a run id."""
    m = RUN_ID.match(run_id)
    if m.group(1):
        return m.group(1), m.group(2), int(m.group(3)), None
    if m.group(4):
        return "dense", m.group(5), int(m.group(6)), float(m.group(4))
    return m.group(7), m.group(8), None, None


def value_of(rec, quantity):
    if quantity == "bubbles at end":
        quantity = "bubbles"
    if quantity == "dense regions at end":
        quantity = "dense regions"
    text = rec["summary"].get(quantity, rec["derived"].get(quantity))
    return number(text)[0]


def mean_error(values):
    values = [v for v in values if math.isfinite(v)]
    if not values:
        return 0, math.nan, math.nan
    n = len(values)
    mean = sum(values) / n
    if n == 1:
        return 1, mean, math.nan
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return n, mean, math.sqrt(var / n)


def fmt(v):
    return "" if not math.isfinite(v) else f"{v:.6g}"


def nucleated(rec):
    return math.isfinite(value_of(rec, "nucleation time"))


def results_rows(records):
    """The rows of results.csv (HEADER's columns), in a fixed order."""
    rows = []
    for figure in ("fig3", "fig4"):
        for engine in ("ed", "dem"):
            recs = [r for i, r in records.items() if kind(i)[:2] == (figure, engine)]
            if not recs:
                continue
            rows.append([figure, engine, str(len(recs)), "seeds nucleated", str(sum(nucleated(r) for r in recs)), ""])
            for q in SCENE_QUANTITIES:
                n, mean, err = mean_error([value_of(r, q) for r in recs])
                rows.append([figure, engine, str(n), q, fmt(mean), fmt(err)])
    for engine in ("ed", "dem"):
        scan = sorted((kind(i)[3], r) for i, r in records.items() if kind(i)[:2] == ("dense", engine))
        if not scan:
            continue
        dense = [n0 for n0, r in scan if nucleated(r) and value_of(r, "dense regions") > 0]
        seeds = str(len({kind(i)[2] for i in records if kind(i)[:2] == ("dense", engine)}))
        # The band is bounded only by the densities scanned: their count and range say how far.
        rows.append(["dense", engine, seeds, "n0 scanned", str(len(scan)), ""])
        rows.append(["dense", engine, seeds, "lowest n0 scanned", fmt(scan[0][0]), ""])
        rows.append(["dense", engine, seeds, "highest n0 scanned", fmt(scan[-1][0]), ""])
        rows.append(["dense", engine, seeds, "band low", fmt(min(dense)) if dense else "", ""])
        rows.append(["dense", engine, seeds, "band high", fmt(max(dense)) if dense else "", ""])
        for n0, r in scan:
            for q in ("nucleation time", "dense regions at end", "dense density", "bubble density", "simulated time"):
                rows.append(["dense", engine, "1", f"{q} at n0 = {n0:g}", fmt(value_of(r, q)), ""])
    if "fig5-ed" in records:
        r = records["fig5-ed"]
        seeds = seeds_of(r)
        for q in ("critical q", "critical n0"):
            v, e = number(r["summary"].get(q))
            rows.append(["fig5", "ed", seeds, q, fmt(v), fmt(e)])
    for engine in ("ed", "dem"):
        r = records.get(f"lever-{engine}")
        if r is None:
            continue
        for q, c in coexistence(r).items():
            for side, (v, e) in zip(("low", "high"), c):
                rows.append(["lever", engine, seeds_of(r), f"coexistence {side} at q = {q:g}", fmt(v), fmt(e)])
    for engine in ("ed", "dem"):
        r = records.get(f"spinodal-{engine}")
        if r is None:
            continue
        for q, (low, high) in spinodals(r).items():
            rows.append(["spinodal", engine, seeds_of(r), f"upper spinodal at q = {q:g}", fmt(high[0]), fmt(high[1])])
    return rows


def seeds_of(rec):
    m = re.search(r"--seeds (\d+)", rec["command"])
    return m.group(1) if m else ("6" if "--preset paper" in rec["command"] else "")


def pair_per_q(rec, pattern):
    """q -> ((value, error), (value, error)): the two figures that `pattern` (a regex with
    two groups) finds on a line of each q's analysis in a sweep's record; nan for a q
    whose lines have none."""
    out, q = {}, None
    for line in rec["lines"]:
        m = re.match(r"q ([0-9.eE+-]+): loop", line)
        if m:
            q = float(m.group(1))
            out[q] = ((math.nan, math.nan), (math.nan, math.nan))
        m = re.match(pattern, line)
        if m and q is not None:
            out[q] = (number(m.group(1)), number(m.group(2)))
    return out


def coexistence(rec):
    """q -> ((low, error), (high, error)) of a sweep's equal-area coexistence, where the
    sweep found it; q's without it map to nan."""
    return pair_per_q(rec, r"\s+coexistence (.+?), (.+?) at p_xx")


def spinodals(rec):
    """q -> ((low, error), (high, error)) of a sweep's spinodals, nan where a q has no
    loop or a spinodal lies past the sweep's densities."""
    return pair_per_q(rec, r"\s+spinodals:? (.+?), (.+?)(?:; Maxwell| \(the loop runs past)")


def csv_text(rows):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(HEADER)
    w.writerows(rows)
    return buf.getvalue()


def end_time(rec):
    m = re.search(r"stopped at t = ([0-9.eE+-]+)", rec["end"])
    return f"stopped at t = {float(m.group(1)):g}" if m else rec["end"]


def cell(v, e=math.nan, digits=3):
    if not math.isfinite(v):
        return "-"
    return f"{v:.{digits}g}" + (f" +- {e:.2g}" if math.isfinite(e) else "")


def tables(records):
    """name -> markdown of each generated table of docs/paper.md."""
    out = {}
    lines = ["| run | end | nucleation time | standing bubbles born at | bubbles / dense regions at end | "
             "bubble density | dense density | edge speed | front speed | oscillation period, damping | "
             "merges, evaporations | wall s per time unit |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for i, r in records.items():
        figure, engine, _, _ = kind(i)
        if figure not in ("fig3", "fig4"):
            continue
        v = lambda q: value_of(r, q)  # noqa: E731
        lines.append(f"| {i} | {end_time(r)} | {cell(v('nucleation time'), digits=5)} | "
                     f"{r['derived'].get('standing bubbles born at', '-')} | "
                     f"{cell(v('bubbles'))} / {cell(v('dense regions'))} | {cell(v('bubble density'))} | "
                     f"{cell(v('dense density'))} | {cell(v('bubble edge speed'))} | {cell(v('front speed'))} | "
                     f"{cell(v('size oscillation period'))}, {cell(v('size oscillation damping time'))} | "
                     f"{cell(v('merges'))}, {cell(v('evaporations'))} | {cell(v('wall seconds per time unit'))} |")
    out["runs"] = "\n".join(lines)
    lines = ["| n0 | Lx | engine | end | nucleation time | dense regions at end | dense density | gas density |",
             "|---|---|---|---|---|---|---|---|"]
    for i, r in sorted(records.items(), key=lambda kv: (kind(kv[0])[3] or 0, kind(kv[0])[1])):
        figure, engine, _, n0 = kind(i)
        if figure != "dense":
            continue
        lx = 153600 / (n0 * 100)
        lines.append(f"| {n0:g} | {lx:g} | {engine} | {end_time(r)} | {cell(value_of(r, 'nucleation time'), digits=5)} | "
                     f"{cell(value_of(r, 'dense regions'))} | {cell(value_of(r, 'dense density'))} | "
                     f"{cell(value_of(r, 'bubble density'))} |")
    out["dense"] = "\n".join(lines)
    lines = ["| figure | engine | seeds | quantity | value | error |", "|---|---|---|---|---|---|"]
    lines += ["| " + " | ".join(row) + " |" for row in results_rows(records)]
    out["results"] = "\n".join(lines)
    return out


def fill(document, generated):
    """document with each `<!-- paper:NAME -->...<!-- /paper:NAME -->` block replaced by
    generated[NAME]."""
    for name, body in generated.items():
        pattern = re.compile(r"(<!-- paper:%s -->\n).*?(<!-- /paper:%s -->)" % (name, name), re.S)
        document = pattern.sub(lambda m: m.group(1) + body + "\n" + m.group(2), document)
    return document


def derive(h5_path):
    """The record's lines read from a run's HDF5 file (its .partial while unfinished):
    the confirmed regions over time, and what became of the bubbles that ended before the
    run did: merged into another bubble (its last extent overlaps a bubble that lives on)
    or evaporated (nothing overlaps it)."""
    import h5py
    import numpy as np

    os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    lines = []
    with h5py.File(h5_path, "r") as f:
        if "/phases/time" not in f:
            return lines
        t = f["/phases/time"][:]
        bubbles, dense = f["/phases/bubbles"][:], f["/phases/dense_regions"][:]
        lines.append(f"regions sampled: {len(t)}")
        # The counts at tenths of the run (and its end), a series short enough to keep.
        picks = sorted(set(np.linspace(0, len(t) - 1, 11).astype(int))) if len(t) else []
        lines.append("bubbles over time: " + " ".join(f"{t[k]:g}:{int(bubbles[k])}" for k in picks))
        lines.append("dense regions over time: " + " ".join(f"{t[k]:g}:{int(dense[k])}" for k in picks))
        if "/phases/regions/id" not in f:
            return lines
        g = f["/phases/regions"]
        ids, dilute, last = g["id"][:], g["dilute"][:], g["last_seen"][:]
        owner, ht, hl, hr = g["history_region"][:], g["history_time"][:], g["history_left"][:], g["history_right"][:]
        lx = float(f["/parameters"].attrs["lx"])
        end = t[-1] if len(t) else 0
        merges = evaporations = 0
        for k, rid in enumerate(ids):
            if not dilute[k] or last[k] >= end:
                continue
            mine = owner == rid
            left, right = hl[mine][-1] % lx, hr[mine][-1] % lx
            merged = False
            for j, other in enumerate(ids):
                if other == rid or not dilute[j] or last[j] <= last[k]:
                    continue
                theirs = (owner == other) & (ht > last[k])
                if not np.any(theirs):
                    continue
                k0 = np.argmax(theirs)
                ol, orr = hl[k0] % lx, hr[k0] % lx
                if overlaps(left, right, ol, orr, lx):
                    merged = True
                    break
            merges += merged
            evaporations += not merged
        born = g["born"][:]
        standing = [born[k] for k in range(len(ids)) if dilute[k] and last[k] >= end]
        lines.append("standing bubbles born at: " + (" ".join(f"{b:g}" for b in sorted(standing)) or "none"))
        lines.append(f"first standing bubble born: {min(standing):g}" if standing else
                     "first standing bubble born: none")
        lines.append(f"confirmed bubbles: {int(np.sum(dilute > 0))}")
        lines.append(f"confirmed dense regions: {int(np.sum(dilute == 0))}")
        lines.append(f"merges: {merges}")
        lines.append(f"evaporations: {evaporations}")
    return lines


def overlaps(a0, a1, b0, b1, lx):
    """Whether two periodic intervals [a0, a1] and [b0, b1] (folded into [0, lx)) meet."""
    def pieces(lo, hi):
        return [(lo, hi)] if lo <= hi else [(lo, lx), (0, hi)]
    return any(x0 <= y1 and y0 <= x1 for x0, x1 in pieces(a0, a1) for y0, y1 in pieces(b0, b1))


def derive_sweep(h5_path):
    """The record's lines read from a finished shaker-eos file: each state point's p_xx,
    the mean over its seeds and the standard error of that mean, so that a report can
    quote the points a loop was fitted to. Collapsed points are left out and counted, as
    the analysis leaves them out (which also drops an n0 left with fewer than two seeds)."""
    import h5py
    import numpy as np

    os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    with h5py.File(h5_path, "r") as f:
        if "/points/pxx" not in f:
            return []
        p = {k: f["/points/" + k][()] for k in ("q", "n0", "pxx", "collapsed")}
    lines = []
    for q, n0 in sorted({(float(a), float(b)) for a, b in zip(p["q"], p["n0"])}):
        at = (p["q"] == q) & (p["n0"] == n0)
        kept = p["pxx"][at & (p["collapsed"] == 0)]
        left = int(np.count_nonzero(at)) - kept.size
        if kept.size == 0:
            lines.append(f"pxx at q {q:g}, n0 {n0:g}: none ({left} collapsed)")
            continue
        error = kept.std(ddof=1) / math.sqrt(kept.size) if kept.size > 1 else math.nan
        lines.append(f"pxx at q {q:g}, n0 {n0:g}: {kept.mean():.6g} +- {error:.2g} over {kept.size} seeds"
                     + (f" ({left} collapsed)" if left else ""))
    return lines

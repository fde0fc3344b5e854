#!/usr/bin/env bash
# The phase-separation scenes at their fast presets (docs/scenes.md), both engines:
#  - shaker-bubble separates: nucleation is stochastic (about 4 seeds in 5 nucleate by
#    t = 8000, twice the preset's length, with either engine), so over 6 seeds run to
#    t = 8000 at least half end with a
#    confirmed bubble, and the phases' densities (means over the seeds that have them)
#    agree between the DEM and the event-driven engine within 3 combined standard errors;
#  - shaker-dense-nucleation (event-driven) forms dense regions;
#  - shaker-tilted at its fast preset (m g Ly = 0.03 T_wall) separates with either engine,
#    and the phases' densities (means over 4 seeds) agree between the DEM and the
#    event-driven engine within 3 combined standard errors;
#  - shaker-tilted with a strong gravity along -y (m g Ly = 30 T_wall: the gas lies on the
#    bottom) does not separate along x.
# Usage: scenes_validation_test.sh BIN_DIR OUT_DIR (the runs are kept there).
set -euo pipefail
bin=$1
out=$2/scenes
mkdir -p "$out"
rm -f "$out"/*
"$bin/shaker-bubble" --engine ed --ensemble 6 --t-end 8000 --quiet --out "$out/bubble-ed.h5" | tee "$out/bubble-ed.txt"
"$bin/shaker-bubble" --engine dem --ensemble 6 --t-end 8000 --quiet --out "$out/bubble-dem.h5" | tee "$out/bubble-dem.txt"
"$bin/shaker-dense-nucleation" --engine ed --quiet --out "$out/dense-ed.h5" | tee "$out/dense-ed.txt"
"$bin/shaker-tilted" --engine ed --ensemble 4 --quiet --out "$out/tilted-ed.h5" | tee "$out/tilted-ed.txt"
"$bin/shaker-tilted" --engine dem --ensemble 4 --quiet --out "$out/tilted-dem.h5" | tee "$out/tilted-dem.txt"
"$bin/shaker-tilted" --gravity 0 -1 --t-end 2000 --quiet --out "$out/tilted-strong.h5" | tee "$out/tilted-strong.txt"
/usr/bin/python3 - "$out" <<'PY'
import sys
import h5py
import numpy as np
out = sys.argv[1]
failures = []
means = {}
for scene in ("bubble", "tilted"):
    for engine in ("ed", "dem"):
        with h5py.File(f"{out}/{scene}-{engine}.h5") as f:
            m = f["/members"]
            bubbles, times = m["bubbles"][:], m["nucleation_time"][:]
            print(f"{scene} ({engine}): bubbles at the end {bubbles}, nucleation times {times}")
            if not 2 * (bubbles >= 1).sum() >= len(bubbles):
                failures.append(f"{scene} ({engine}): fewer than half the seeds ended with a bubble: {bubbles}")
            for phase in ("bubble_density", "dense_density"):
                v = m[phase][:]
                v = v[np.isfinite(v)]
                means[scene, engine, phase] = (v.mean(), v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else np.inf)
    for phase in ("bubble_density", "dense_density"):
        (a, ea), (b, eb) = means[scene, "ed", phase], means[scene, "dem", phase]
        z = abs(a - b) / np.hypot(ea, eb)
        print(f"{scene} {phase}: ed {a:.4f} +- {ea:.4f}, dem {b:.4f} +- {eb:.4f}: {z:.1f} combined errors apart")
        if not z <= 3:
            failures.append(f"{scene}: {phase} differs between the engines by {z:.1f} errors")
with h5py.File(f"{out}/dense-ed.h5") as f:
    dense = f["/summary"].attrs["dense regions"]
    print(f"dense nucleation (ed): {dense:g} dense regions at the end")
    if not dense >= 1:
        failures.append("dense nucleation formed no dense region")
with h5py.File(f"{out}/tilted-strong.h5") as f:
    s = f["/summary"].attrs
    print(f"tilted, g = (0, -1): {s['bubbles']:g} bubbles, {s['dense regions']:g} dense regions")
    if s["bubbles"] != 0 or s["dense regions"] != 0:
        failures.append("a gas lying on the bottom separated along x")
if failures:
    sys.exit("FAIL: " + "; ".join(failures))
print("ok: the fast scenes show their phenomena")
PY

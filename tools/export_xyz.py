#!/usr/bin/python3
"""Writes a shaker run's particle snapshots (/snapshots, --snapshot-every) as one
extended-XYZ file, a frame per snapshot, for OVITO (or ASE, VMD): the periodic box
(Lx along x, Ly along y, a unit depth along z), the time of each frame, and per disk
its id, position (x folded into the box), velocity and radius (0.5: sigma = 1).

Usage: /usr/bin/python3 tools/export_xyz.py RUN.h5 [OUT.xyz]   (default: RUN.xyz)
"""
import os
import sys

import h5py
import numpy as np


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    path = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else path.rsplit(".", 1)[0] + ".xyz"
    with h5py.File(path, "r") as f:
        if "/snapshots" not in f or len(f["/snapshots"]) == 0:
            sys.exit(f"export_xyz: {path} holds no particle snapshots (run with --snapshot-every)")
        p = f["/parameters"].attrs
        lx, ly = float(p["lx"]), float(p["ly"])
        lattice = f'Lattice="{lx:.17g} 0 0 0 {ly:.17g} 0 0 0 1" pbc="T F F"'
        props = "Properties=species:S:1:pos:R:3:id:I:1:velo:R:3:radius:R:1"
        frames = sorted(f["/snapshots"].keys())
        with open(out + ".partial", "w") as xyz:
            for name in frames:
                s = f["/snapshots"][name]
                x, y, vx, vy, ids = s["x"][:], s["y"][:], s["vx"][:], s["vy"][:], s["id"][:]
                xyz.write(f"{len(x)}\n{lattice} {props} Time={float(s.attrs['time']):.17g}\n")
                rows = np.column_stack([np.mod(x, lx), y, ids, vx, vy])
                for r in rows:
                    xyz.write(f"D {r[0]:.9g} {r[1]:.9g} 0 {int(r[2])} {r[3]:.9g} {r[4]:.9g} 0 0.5\n")
    os.replace(out + ".partial", out)
    print(f"export_xyz: wrote {len(frames)} frames to {out}")


if __name__ == "__main__":
    main()

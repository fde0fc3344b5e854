#!/usr/bin/python3
"""Plots any shaker file, choosing the picture from what it holds: an equation-of-state
sweep (shaker-eos: plot_eos.py), a normal-form run or its phase diagram
(shaker-normal-form, shaker-normal-form-diagram: plot_normal_form.py), a run with phases
or an ensemble of them (the phase scenes: plot_phases.py), or any other run of a box
(plot_run.py).

Usage: /usr/bin/python3 tools/plot.py FILE.h5 [OUT.png]   (default: FILE.png)
"""
import importlib
import sys

import h5py


def kind(path):
    with h5py.File(path, "r") as f:
        if "points" in f:
            return "plot_eos"
        if "cells" in f or "u_xt" in f:
            return "plot_normal_form"
        if "phases" in f or "members" in f:
            return "plot_phases"
        return "plot_run"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    importlib.import_module(kind(sys.argv[1])).main()


if __name__ == "__main__":
    main()

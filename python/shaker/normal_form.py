"""The paper's normal form (Eq. 4) from Python: ``shaker-normal-form`` run in this
process, its fields and series returned as arrays."""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field

import numpy as np

from ._shaker import normal_form_command
from .files import open as open_file
from .simulation import flags_of


@dataclass
class NormalFormRun:
    """A normal-form run's file, read: ``time``, ``x``, ``u`` and ``j`` (u(x, t) and the
    momentum density, rows x grid points), ``series`` (``/timeseries``: h, dissipation,
    bubbles, u_min, u_max), ``parameters`` (eps, nu, length, points, dt, ...), ``summary``
    and ``output``."""
    time: np.ndarray = field(repr=False)
    x: np.ndarray = field(repr=False)
    u: np.ndarray = field(repr=False)
    j: np.ndarray = field(repr=False)
    series: dict = field(repr=False)
    parameters: dict = field(default_factory=dict)
    summary: dict = field(default_factory=dict)
    output: str = ""


def solve(**parameters: object) -> NormalFormRun:
    """Runs ``shaker-normal-form`` with its flags as keywords (``eps=-0.1``, ``nu=0.5``,
    ``length=200``, ``t_end=500``, ``preset=...``, ``out=...``) in this process and returns
    the NormalFormRun. ``out`` defaults to ``normal_form.h5`` in a new temporary directory.
    A bad value raises ValueError with the command's message."""
    if parameters.get("out") is None:
        parameters["out"] = os.path.join(tempfile.mkdtemp(prefix="shaker-"), "normal_form.h5")
    normal_form_command(flags_of({"quiet": True, **parameters}))
    return read(parameters["out"])


def read(path: str | os.PathLike) -> NormalFormRun:
    """A normal-form run's file."""
    with open_file(path) as f:
        if f.attributes.get("engine") != "normal-form":
            raise ValueError(f"{f.path} is not a normal-form run (its engine is {f.attributes.get('engine')!r})")
        series = {d.split("/", 1)[1]: f[d] for d in f.datasets if d.startswith("timeseries/")}
        parameters = f.attributes_of("parameters")
        return NormalFormRun(time=f["u_xt/time"], x=f["u_xt/x"], u=f["u_xt/u"], j=f["u_xt/j"], series=series,
                             parameters=parameters, summary=dict(f.summary), output=f.path)


__all__ = ["NormalFormRun", "solve", "read"]

"""The equation of state from Python: ``shaker-eos`` run in this process, its points and
analysis returned as arrays and dicts."""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field

import numpy as np

from ._shaker import eos_command
from .files import open as open_file
from .simulation import flags_of


@dataclass
class Sweep:
    """A sweep's file, read: ``points`` (``/points``: one array per column, a row per
    (q, n0, seed), with ``density_profile`` and ``temperature_profile`` as rows x bins),
    ``analysis`` (per q, in increasing q: loop, spinodals, Maxwell point, coexisting
    densities and their errors, as the report prints them), ``summary`` (the report's
    figures, the critical point among them) and ``output``."""
    points: dict = field(repr=False)
    analysis: list = field(repr=False)
    summary: dict = field(default_factory=dict)
    output: str = ""

    def curve(self, q: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """p_xx(n0) at ``q``: the densities, the mean p_xx over the seeds and its standard
        error."""
        at = np.isclose(self.points["q"], q, rtol=1e-12, atol=1e-15)
        if not at.any():
            raise ValueError(f"q {q:g} is not in the sweep (its q: {sorted(set(self.points['q']))})")
        n0 = np.unique(self.points["n0"][at])
        pxx = [self.points["pxx"][at & (self.points["n0"] == n)] for n in n0]
        return n0, np.array([p.mean() for p in pxx]), np.array(
            [p.std(ddof=1) / np.sqrt(len(p)) if len(p) > 1 else np.nan for p in pxx])


def sweep(**parameters: object) -> Sweep:
    """Runs ``shaker-eos`` with its flags as keywords (``q=[0.006, 0.02]``,
    ``n0=[0.05, 0.1, ...]``, ``seeds=3``, ``engine="ed"``, ``preset="fast"``, ``jobs=2``,
    ``out=...``) in this process and returns the Sweep. ``out`` defaults to ``eos.h5`` in a
    new temporary directory. A bad value raises ValueError with the command's message;
    Ctrl-C stops the sweep with its checkpoint (KeyboardInterrupt), and the same call with
    ``resume=True`` continues it."""
    if parameters.get("out") is None:
        parameters["out"] = os.path.join(tempfile.mkdtemp(prefix="shaker-"), "eos.h5")
    eos_command(flags_of({"quiet": True, **parameters}))
    return read(parameters["out"])


def read(path: str | os.PathLike) -> Sweep:
    """A sweep's file (a finished one, or the .partial of a stopped one): its points,
    analysis and summary."""
    with open_file(path) as f:
        if "points/n0" not in f.datasets:
            raise ValueError(f"{f.path} holds no sweep's points")
        points = {d.split("/", 1)[1]: f[d] for d in f.datasets if d.startswith("points/")}
        analysis = [f.attributes_of(f"analysis/{name}")
                    for name in sorted(f.groups("analysis"), key=lambda n: int(n[1:]))]
        return Sweep(points=points, analysis=analysis, summary=dict(f.summary), output=f.path)


__all__ = ["Sweep", "sweep", "read"]

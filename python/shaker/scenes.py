"""The paper's scenes as functions: each runs its scene to its end and returns what it
measured. ``bubble(preset="fast", engine="ed", seed=3)`` is ``shaker-bubble --preset fast
--engine ed --seed 3``, run in this process."""
from __future__ import annotations

from dataclasses import dataclass, field

from .files import open as open_file
from .simulation import Simulation


@dataclass
class SceneRun:
    """A scene's completed run: ``summary`` (the dict the command prints), ``series``
    (``/timeseries``: time, temperature, ...), ``rho_xt`` (row times, bin centres and
    rho(x, t)), ``phases`` (the phase observer's series: time, bubbles, dense regions, their
    densities, ...; empty for the plain box) and ``output``, the run's file."""
    summary: dict
    series: dict = field(repr=False)
    rho_xt: tuple = field(repr=False)
    phases: dict = field(repr=False)
    output: str = ""


def run(scene: str, **parameters: object) -> SceneRun:
    """Runs ``scene`` (box, bubble, coarsening, dense-nucleation, tilted) with the
    command's flags as keywords to its ``t_end`` and returns its SceneRun."""
    sim = Simulation(scene, **parameters)
    summary = sim.run()
    with open_file(sim.output) as f:
        phases = {d.split("/", 1)[1]: f[d] for d in f.datasets
                  if d.startswith("phases/") and f.ndim(d) == 1}
    return SceneRun(summary=summary, series=sim.series(), rho_xt=sim.rho_xt(), phases=phases, output=sim.output)


def box(**parameters: object) -> SceneRun:
    """``shaker-box``: the vibrated box."""
    return run("box", **parameters)


def bubble(**parameters: object) -> SceneRun:
    """``shaker-bubble``: a bubble nucleates in a metastable gas (the paper's Figs. 2-3)."""
    return run("bubble", **parameters)


def coarsening(**parameters: object) -> SceneRun:
    """``shaker-coarsening``: spinodal decomposition and coarsening (the paper's Fig. 4)."""
    return run("coarsening", **parameters)


def dense_nucleation(**parameters: object) -> SceneRun:
    """``shaker-dense-nucleation``: dense regions nucleate in a dilute metastable gas."""
    return run("dense-nucleation", **parameters)


def tilted(**parameters: object) -> SceneRun:
    """``shaker-tilted``: the phase separation on an inclined table."""
    return run("tilted", **parameters)


__all__ = ["SceneRun", "run", "box", "bubble", "coarsening", "dense_nucleation", "tilted"]

"""The Simulation: a run of shaker-box held in memory and advanced on demand."""
from __future__ import annotations

import os
import tempfile
from typing import Iterable, Mapping, Sequence

import numpy as np

from ._shaker import BoxRun


def flags_of(parameters: Mapping[str, object]) -> list[str]:
    """The command's flags for keyword parameters: ``lx=200`` is ``--lx 200``,
    ``adapt_skin=False`` is ``--adapt-skin false``, ``gravity=(0, -1)`` is
    ``--gravity 0 -1``, ``overwrite=True`` is ``--overwrite``."""
    flags: list[str] = []
    for name, value in parameters.items():
        flag = "--" + name.replace("_", "-")
        if value is None:
            continue
        if value is True and name in _SWITCHES:
            flags.append(flag)
        elif value is False and name in _SWITCHES:
            continue
        elif isinstance(value, bool):
            flags += [flag, "true" if value else "false"]
        elif isinstance(value, (list, tuple, np.ndarray)):
            flags += [flag, *(_text(v) for v in value)]
        else:
            flags += [flag, _text(value)]
    return flags


# The flags that take no value.
_SWITCHES = {"overwrite", "resume", "quiet"}


def _text(value: object) -> str:
    return repr(float(value)) if isinstance(value, float) else str(value)


class Simulation:
    """A run of ``shaker-box``: the vibrated box, either engine, any bottom wall rule.

    Parameters are the command's flags as keywords (``lx``, ``ly``, ``n0`` or ``n``,
    ``q``, ``engine`` = ``"dem"`` or ``"ed"``, ``contact_law``, ``bottom_wall``, ``gravity``,
    ``seed``, ``t_end``, ``out``, ...; ``shaker-box --help`` lists them all, the dashes
    written as underscores). ``out`` (the run's HDF5 file) defaults to ``run.h5`` in a new
    temporary directory. A bad value raises ValueError with the command's one-line message.
    The run is quiet (no progress line) unless ``quiet=False`` is given.
    """

    def __init__(self, **parameters: object) -> None:
        self._start(flags_of({"quiet": True, **parameters}))

    @classmethod
    def from_flags(cls, flags: Sequence[str]) -> "Simulation":
        """The run ``shaker-box FLAGS...`` would make, from its command line (without the
        program's name); with ``--resume``, the stopped run on ``--out``, continued."""
        sim = cls.__new__(cls)
        sim._start(list(flags))
        return sim

    def _start(self, flags: list[str]) -> None:
        if not any(f == "--out" or f.startswith("--out=") for f in flags):
            flags = flags + ["--out", os.path.join(tempfile.mkdtemp(prefix="shaker-"), "run.h5")]
        self.flags = list(flags)
        self._run = BoxRun.start(self.flags)

    # Running
    def advance_to(self, t: float) -> None:
        """Runs on to time ``t``, sampling on the run's grids; before ``t_end`` it stops at
        ``t`` with a checkpoint (the run can be continued from there, in this process or
        with ``shaker-box --out OUT --resume``), at ``t_end`` it completes and writes its
        file. The GIL is released while it runs. Ctrl-C stops it at the next slice with a
        checkpoint and raises KeyboardInterrupt; the simulation can then be advanced again."""
        self._run.advance_to(float(t))

    def run(self, t: float | None = None) -> dict:
        """Runs to ``t`` (default: ``t_end``) and returns the summary."""
        self.advance_to(self.t_end if t is None else t)
        return self.summary()

    def run_in_steps(self, times: Iterable[float]):
        """Advances to each of ``times`` in turn, yielding the simulation after each (to
        watch a run: update a plot, print the temperature)."""
        for t in times:
            self.advance_to(t)
            yield self

    # What the engine counts
    @property
    def time(self) -> float:
        return self._run.time

    @property
    def t_end(self) -> float:
        return self._run.t_end

    @property
    def steps(self) -> int:
        """Time steps taken (0 for the event-driven engine)."""
        return self._run.steps

    @property
    def events(self) -> int:
        """Events processed (0 for the time-stepped engine)."""
        return self._run.events

    @property
    def collisions(self) -> int:
        """Pair contacts begun."""
        return self._run.collisions

    @property
    def wall_hits(self) -> int:
        return self._run.wall_hits

    @property
    def n(self) -> int:
        """The number of disks."""
        return self._run.size

    @property
    def engine(self) -> str:
        return self._run.engine

    @property
    def completed(self) -> bool:
        return self._run.completed

    @property
    def output(self) -> str:
        """The run's file: complete once the run has reached ``t_end``."""
        return self._run.output

    @property
    def warnings(self) -> list[str]:
        return list(self._run.warnings)

    def summary(self) -> dict:
        """The summary the command prints, keyed exactly as printed (``"state digest"``,
        ``"mean temperature"``, ...), of the run as it is now; numbers as floats."""
        return self._run.summary()

    def state(self) -> dict[str, np.ndarray]:
        """The disks now, by disk id: ``x``, ``y`` (positions, in disk diameters) and
        ``vx``, ``vy`` (velocities at the positions' time, in units of the wall's thermal
        speed). Copies: changing them does not change the run."""
        x, y, vx, vy = self._run.state()
        return {"x": x, "y": y, "vx": vx, "vy": vy}

    @property
    def positions(self) -> np.ndarray:
        """The disks' positions, shape (n, 2), by disk id."""
        s = self.state()
        return np.column_stack([s["x"], s["y"]])

    @property
    def velocities(self) -> np.ndarray:
        """The disks' velocities, shape (n, 2), by disk id."""
        s = self.state()
        return np.column_stack([s["vx"], s["vy"]])

    def __repr__(self) -> str:
        return (f"<shaker.Simulation {self.engine}, {self.n} disks, t = {self.time:g} of {self.t_end:g}"
                f"{', completed' if self.completed else ''}: {self.output}>")
